//! Images as numbers, in plain Rust: `quality` measures one against another (PSNR and SSIM in
//! linear light, the silhouette band); `supersample` filters antialiasing samples down to
//! pixels; `matte` gives a transparent background from renders on black and white; `npy` writes a
//! float image (the view depth) as NumPy reads it.

pub mod matte;
pub mod npy;
pub mod quality;
pub mod supersample;
