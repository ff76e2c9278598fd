//! Movies: camera paths with focus and lens keyframes and what a movie shows when (`path`,
//! `spline`, `turntable`, `script`: plain Rust), one way of showing a moment of it through the
//! app's systems (`play`), the engine of offline, frame-exact recording to MP4, GIF or PNG
//! frames (`record`; the `record` command in `crate::cli::record` drives it), shards of a movie
//! rendered apart and checked before they are joined (`shard`), and authoring and preview in
//! the window (`preview`).

pub mod path;
pub mod play;
pub mod preview;
pub mod record;
pub mod script;
pub mod shard;
pub mod spline;
pub mod turntable;

pub use path::{CameraPath, Focus, Keyframe, Shot};
pub use play::{MovieMoment, MovieSamples};
pub use script::Script;
pub use spline::Easing;
pub use turntable::Turntable;
