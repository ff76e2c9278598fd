//! A trajectory whose frames come out with the molecules whole: the mode is applied where the
//! frame is decoded (on the decoder thread, in playback), each frame in the box it states.

use super::Periodic;
use crate::trajectory::{FrameInfo, FrameSource, Trajectory, TrajectoryError};
use glam::Vec3;
use std::path::PathBuf;
use std::sync::Arc;

/// A [`FrameSource`] that applies a [`Periodic`] mode to every frame it reads.
pub struct PeriodicFrames {
    source: Box<dyn FrameSource>,
    periodic: Arc<Periodic>,
    path: PathBuf,
}

impl PeriodicFrames {
    /// The same trajectory, its frames made whole by `periodic`.
    pub fn wrap(trajectory: Trajectory, periodic: Arc<Periodic>) -> Trajectory {
        let Trajectory { source, path, warnings } = trajectory;
        let source = Box::new(Self { source, periodic, path: path.clone() });
        Trajectory { source, path, warnings }
    }
}

impl FrameSource for PeriodicFrames {
    fn atom_count(&self) -> usize {
        self.source.atom_count()
    }

    fn frame_count(&self) -> usize {
        self.source.frame_count()
    }

    fn read_frame(&mut self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let info = self.source.read_frame(index, out)?;
        self.periodic.apply(out, info.cell.as_ref()).map_err(|m| TrajectoryError::frame(&self.path, index, m))?;
        Ok(info)
    }
}
