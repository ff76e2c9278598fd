//! Movies: camera paths with focus and lens keyframes (`path`, `spline`: plain Rust) and their
//! offline, frame-exact recording to MP4, GIF or PNG frames (`record`).

pub mod path;
pub mod record;
pub mod spline;
pub mod turntable;

pub use path::{CameraPath, Focus, Keyframe, Shot};
pub use spline::Easing;
pub use turntable::Turntable;
