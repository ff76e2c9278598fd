//! Camera and lens maths, plain Rust: the look-at pinhole camera and a structure's oriented
//! first view, the thin lens and its circle of confusion, the coverage function, the
//! lens-averaged normal and the lens sample patterns; outlines' halos.

pub mod camera;
pub mod coverage;
pub mod dof_mode;
pub mod error;
pub mod lens;
pub mod lens_average;
pub mod lens_pattern;
pub mod orient;
pub mod outline;

pub use camera::{DEFAULT_FOV_Y_DEGREES, LookAt, NEAR_PLANE_ANGSTROM};
pub use coverage::{SHARP_COC_INVERSE, disc_overlap, lens_coverage};
pub use dof_mode::{DofMode, MAX_LENS_MASK_SAMPLES, MAX_SAMPLES};
pub use error::OpticsError;
pub use lens::{DEFAULT_F_NUMBER, Lens, VIEWER_F_NUMBER, jitter_projection, lens_sample_camera, pixel_jitter};
pub use lens_average::{MEAN_NORMAL_ROWS, MEAN_NORMAL_TERMS, MeanNormalFit};
pub use lens_pattern::fibonacci_disc;
pub use outline::Outline;
