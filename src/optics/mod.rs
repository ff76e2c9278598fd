//! Camera and lens maths, plain Rust: the look-at pinhole camera every mode shares.

pub mod camera;

pub use camera::{LookAt, NEAR_PLANE_ANGSTROM};
