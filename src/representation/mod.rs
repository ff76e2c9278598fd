//! Representations: how a structure is drawn, in plain Rust. `style` says how each atom and
//! bond is drawn (spheres, ball-and-stick, licorice, hidden; sizes; per-selection rules);
//! `bonds` perceives the bonds sticks are drawn for.

pub mod bonds;
pub mod style;
