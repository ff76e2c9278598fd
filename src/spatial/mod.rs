//! Spatial look-ups over atoms, in plain Rust, for the rooms that search neighbourhoods:
//! ambient occlusion, bond perception and selections' `within`.

mod grid;

pub use grid::Grid;
