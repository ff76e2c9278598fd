//! Input in the window: camera control now; picking and selection build on it.

pub mod orbit;

pub use orbit::{OrbitCamera, OrbitPlugin};
