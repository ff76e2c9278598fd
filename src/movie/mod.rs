//! Movies: camera paths with focus and lens keyframes (`path`, `spline`, `turntable`: plain
//! Rust), and authoring and preview in the window (`preview`). Their offline, frame-exact
//! recording to MP4, GIF or PNG frames is the `record` command (`crate::cli::record`).

pub mod path;
pub mod preview;
pub mod spline;
pub mod turntable;

pub use path::{CameraPath, Focus, Keyframe, Shot};
pub use spline::Easing;
pub use turntable::Turntable;
