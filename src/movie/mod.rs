//! Movies: camera paths with focus and lens keyframes (`path`, `spline`, `turntable`: plain
//! Rust), their offline, frame-exact recording to MP4, GIF or PNG frames (`record`), and
//! authoring and preview in the window (`preview`).

pub mod path;
pub mod preview;
pub mod record;
pub mod spline;
pub mod turntable;

pub use path::{CameraPath, Focus, Keyframe, Shot};
pub use spline::Easing;
pub use turntable::Turntable;
