//! What a movie shows when: a keyframed camera path or a turntable, with the atoms each
//! focus follows resolved against the structure. Plain Rust; `play` shows it through the app's
//! systems, in the window's preview and in `molfocus record` alike.

use super::{CameraPath, Shot, Turntable};
use crate::optics::DofMode;
use glam::Vec3;

/// A movie: what it shows when.
#[derive(Clone, Debug)]
pub enum Script {
    /// A camera path; `focus[k]` holds the atoms keyframe `k` focuses on, if any.
    Path {
        /// The keyframes.
        path: CameraPath,
        /// Per keyframe, the atoms (structure indices) it focuses on.
        focus: Vec<Option<Vec<u32>>>,
    },
    /// A turntable, focused on these atoms (None: the centre of the turn).
    Turntable {
        /// The turn.
        turn: Turntable,
        /// The atoms (structure indices) it focuses on.
        focus: Option<Vec<u32>>,
    },
}

impl Script {
    /// How long the movie lasts, s.
    pub fn duration(&self) -> f32 {
        match self {
            Script::Path { path, .. } => path.duration(),
            Script::Turntable { turn, .. } => turn.seconds,
        }
    }

    /// The shot at time `t`; `centroid` says where the centroid of some atoms is now.
    pub fn shot(&self, t: f32, centroid: impl Fn(&[u32]) -> Option<Vec3>) -> Shot {
        match self {
            Script::Path { path, focus } => path.shot(t, |key| focus[key].as_deref().and_then(&centroid)),
            Script::Turntable { turn, focus } => turn.shot(t, focus.as_deref().and_then(centroid)),
        }
    }

    /// Every depth-of-field mode the movie shows, so that settings which depend on the mode
    /// (the lens samples) are checked before the first frame rather than halfway through.
    pub fn modes(&self) -> Vec<DofMode> {
        match self {
            Script::Path { path, .. } => {
                let mut modes: Vec<DofMode> = (0..path.keyframes.len()).map(|k| path.mode_of(k)).collect();
                modes.dedup();
                modes
            }
            Script::Turntable { turn, .. } => vec![turn.mode],
        }
    }
}
