//! Movies: camera paths with focus and lens keyframes (`path`, `spline`, `turntable`: plain
//! Rust), the engine of their offline, frame-exact recording to MP4, GIF or PNG frames
//! (`record`; the `record` command in `crate::cli::record` drives it), and authoring and
//! preview in the window (`preview`).

pub mod path;
pub mod preview;
pub mod record;
pub mod spline;
pub mod turntable;

pub use path::{CameraPath, Focus, Keyframe, Shot};
pub use spline::Easing;
pub use turntable::Turntable;
