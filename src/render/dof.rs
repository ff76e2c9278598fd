//! Depth-of-field settings of a camera: what every mode's room reads (the mode, the lens and
//! the lens samples), and the pixel jitter of the modes that draw lens samples.

use crate::optics::{DofMode, Lens, MAX_SAMPLES, OpticsError};
use bevy::prelude::*;
use bevy::render::extract_component::ExtractComponent;

/// Put on a molecule camera to give it depth of field.
#[derive(Component, Clone, Copy, Debug, PartialEq, ExtractComponent)]
pub struct DepthOfFieldSettings {
    /// How depth of field is drawn.
    pub mode: DofMode,
    /// Focus distance and aperture.
    pub lens: Lens,
    /// Lens samples of the reference mode.
    pub samples: u32,
    /// Reference samples added per frame: all at once headless, a few per frame in the
    /// window so that it refines progressively while the view stands still.
    pub samples_per_frame: u32,
}

impl DepthOfFieldSettings {
    /// All `samples` drawn in each frame (headless rendering; the window refines a few a frame).
    pub fn new(mode: DofMode, lens: Lens, samples: u32) -> Self {
        Self { mode, lens, samples, samples_per_frame: samples }
    }
}

/// Put on a reference or lens-mask view to antialias it for free: each lens sample also looks
/// through its own point of the pixel (`optics::pixel_jitter`), so the result is filtered over
/// the pixel as supersampling would filter it.
#[derive(Component, Clone, Copy, Debug, Default, ExtractComponent)]
pub struct PixelJitter;

impl DepthOfFieldSettings {
    /// Checks the lens and the sample counts.
    pub fn validate(&self) -> Result<(), OpticsError> {
        self.lens.validate()?;
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(OpticsError::Samples(self.samples));
        }
        if self.samples_per_frame == 0 {
            return Err(OpticsError::SamplesPerFrame);
        }
        Ok(())
    }
}
