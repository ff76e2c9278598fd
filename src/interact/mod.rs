//! Input in the window: camera control, picking atoms, click-to-focus.

pub mod orbit;
pub mod picking;

pub use orbit::{OrbitCamera, OrbitPlugin};
pub use picking::nearest_hit;
