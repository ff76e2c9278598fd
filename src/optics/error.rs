//! What a camera, a lens or the lens samples can have wrong: each names the quantity and the
//! value, never the command-line flag (the command line adds its flag).

use crate::optics::MAX_SAMPLES;
use glam::Vec3;

/// A camera or lens setting out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OpticsError {
    /// The focus distance is not a positive number.
    #[error("focus distance must be a positive number of Å, not {0}")]
    FocusDistance(f32),
    /// The aperture radius is negative or not a number.
    #[error("aperture radius must be zero or a positive number of Å, not {0}")]
    ApertureRadius(f32),
    /// The aperture radius is beyond any sensible lens.
    #[error("aperture radius {0} Å is absurd (at most 10000 Å)")]
    AbsurdAperture(f32),
    /// A camera vector or the field of view is not finite.
    #[error("camera vectors and field of view must be finite numbers")]
    NotFinite,
    /// The eye is the point it looks at.
    #[error("eye and target are the same point ({0})")]
    EyeIsTarget(Vec3),
    /// The up vector is zero or along the view direction.
    #[error("up {0} must not be zero or parallel to the view direction")]
    Up(Vec3),
    /// The field of view is outside what a perspective camera takes.
    #[error("field of view {0} degrees is outside 0.5..179")]
    FieldOfView(f32),
    /// Lens samples outside 1..=MAX_SAMPLES.
    #[error("samples must be 1..={MAX_SAMPLES}, not {0}")]
    Samples(u32),
    /// No lens samples drawn per frame.
    #[error("samples per frame must be at least 1")]
    SamplesPerFrame,
}
