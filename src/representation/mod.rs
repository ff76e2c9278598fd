//! Representations: how a structure is drawn, in plain Rust. `style` says how each atom and
//! bond is drawn (spheres, ball-and-stick, licorice, cartoon, hidden; sizes; per-selection
//! rules); `bonds` perceives the bonds sticks are drawn for; `cartoon` builds the polymer's
//! tube and ribbons.

pub mod bonds;
pub mod cartoon;
pub mod style;
