//! Image quality against a reference, as docs/method.md ("How quality is measured") asks:
//! PSNR and SSIM in linear RGB, over the whole image or a mask such as the silhouette band
//! (pixels near depth discontinuities of the pinhole depth buffer). Plain Rust.

/// An image in linear RGB, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Linear RGB per pixel, row by row.
    pub rgb: Vec<[f32; 3]>,
}

/// An sRGB byte as linear light (the sRGB transfer function).
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// [`srgb_to_linear`] of every byte, worked out once.
pub fn srgb8_to_linear_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|c| srgb_to_linear(c as u8)))
}

/// A linear value in [0, 1] (clamped) as an sRGB byte, rounded.
pub fn linear_to_srgb8(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.0031308 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

impl LinearImage {
    /// An RGBA8 sRGB image in linear light (alpha dropped).
    pub fn from_srgb8(rgba: &[u8], width: u32, height: u32) -> Self {
        let lut = srgb8_to_linear_table();
        let rgb = rgba.chunks_exact(4).map(|p| [lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize]]).collect();
        Self { width, height, rgb }
    }

    /// `|a - b|` per pixel, scaled by `gain` and clamped, as sRGB bytes: a diff image to look at.
    pub fn diff_srgb8(&self, other: &Self, gain: f32) -> Vec<u8> {
        self.rgb
            .iter()
            .zip(&other.rgb)
            .flat_map(|(a, b)| {
                let d = [0, 1, 2].map(|k| linear_to_srgb8((a[k] - b[k]).abs() * gain));
                [d[0], d[1], d[2], 255]
            })
            .collect()
    }
}

/// Peak signal-to-noise ratio in dB (peak 1.0) over the pixels where `mask` is true (all if
/// `None`); infinite for identical images.
pub fn psnr(a: &LinearImage, b: &LinearImage, mask: Option<&[bool]>) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height), "images of different sizes");
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, (p, q)) in a.rgb.iter().zip(&b.rgb).enumerate() {
        if mask.is_none_or(|m| m[i]) {
            sum += (0..3).map(|k| ((p[k] - q[k]) as f64).powi(2)).sum::<f64>();
            n += 3;
        }
    }
    if n == 0 {
        return f64::NAN;
    }
    let mse = sum / n as f64;
    if mse == 0.0 { f64::INFINITY } else { 10.0 * (1.0 / mse).log10() }
}

/// Mean structural similarity (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 = 0.01,
/// K2 = 0.03, dynamic range 1), averaged over the three channels and over the pixels where
/// `mask` is true.
pub fn ssim(a: &LinearImage, b: &LinearImage, mask: Option<&[bool]>) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height), "images of different sizes");
    let (w, h) = (a.width as usize, a.height as usize);
    let (c1, c2) = (0.01f32.powi(2), 0.03f32.powi(2));
    let kernel = gaussian_kernel(5, 1.5);
    let mut total = 0.0f64;
    let mut count = 0usize;
    for k in 0..3 {
        let x: Vec<f32> = a.rgb.iter().map(|p| p[k]).collect();
        let y: Vec<f32> = b.rgb.iter().map(|p| p[k]).collect();
        let xx: Vec<f32> = x.iter().map(|v| v * v).collect();
        let yy: Vec<f32> = y.iter().map(|v| v * v).collect();
        let xy: Vec<f32> = x.iter().zip(&y).map(|(p, q)| p * q).collect();
        let [mx, my, sxx, syy, sxy] = [&x, &y, &xx, &yy, &xy].map(|c| blur(c, w, h, &kernel));
        for i in 0..w * h {
            if mask.is_some_and(|m| !m[i]) {
                continue;
            }
            let (vx, vy, cov) = (sxx[i] - mx[i] * mx[i], syy[i] - my[i] * my[i], sxy[i] - mx[i] * my[i]);
            let s = ((2.0 * mx[i] * my[i] + c1) * (2.0 * cov + c2))
                / ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
            total += s as f64;
            count += 1;
        }
    }
    if count == 0 { f64::NAN } else { total / count as f64 }
}

fn gaussian_kernel(half: usize, sigma: f32) -> Vec<f32> {
    let raw: Vec<f32> =
        (0..=2 * half).map(|i| (-((i as f32 - half as f32).powi(2)) / (2.0 * sigma * sigma)).exp()).collect();
    let sum: f32 = raw.iter().sum();
    raw.into_iter().map(|v| v / sum).collect()
}

/// Separable blur with edges clamped.
fn blur(src: &[f32], w: usize, h: usize, kernel: &[f32]) -> Vec<f32> {
    let half = kernel.len() / 2;
    let mut tmp = vec![0.0f32; w * h];
    for y in 0..h {
        for x in 0..w {
            tmp[y * w + x] =
                kernel.iter().enumerate().map(|(i, k)| k * src[y * w + (x + i).saturating_sub(half).min(w - 1)]).sum();
        }
    }
    let mut out = vec![0.0f32; w * h];
    for y in 0..h {
        for x in 0..w {
            out[y * w + x] =
                kernel.iter().enumerate().map(|(i, k)| k * tmp[(y + i).saturating_sub(half).min(h - 1) * w + x]).sum();
        }
    }
    out
}

/// Pixels within `radius` px of a depth discontinuity: neighbours whose view depths differ by
/// more than `jump` Å, or where one is background. `view_depth` is per pixel, not finite (NaN
/// or infinite) for background.
pub fn silhouette_band(view_depth: &[f32], width: u32, height: u32, radius: u32, jump: f32) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    let differs = |a: f32, b: f32| (a.is_finite() != b.is_finite()) || (a.is_finite() && (a - b).abs() > jump);
    let mut edge = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            let d = view_depth[y * w + x];
            let right = x + 1 < w && differs(d, view_depth[y * w + x + 1]);
            let down = y + 1 < h && differs(d, view_depth[(y + 1) * w + x]);
            if right || down {
                edge[y * w + x] = true;
            }
        }
    }
    let r = radius as i64;
    let mut band = vec![false; w * h];
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !edge[(y as usize) * w + x as usize] {
                continue;
            }
            for dy in -r..=r {
                for dx in -r..=r {
                    let (nx, ny) = (x + dx, y + dy);
                    if dx * dx + dy * dy <= r * r && (0..w as i64).contains(&nx) && (0..h as i64).contains(&ny) {
                        band[ny as usize * w + nx as usize] = true;
                    }
                }
            }
        }
    }
    band
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> LinearImage {
        let rgb = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| [f(x, y); 3]).collect();
        LinearImage { width: w, height: h, rgb }
    }

    #[test]
    fn psnr_of_a_known_error() {
        let a = image(16, 16, |x, _| x as f32 / 32.0);
        let b = image(16, 16, |x, _| x as f32 / 32.0 + 0.1);
        assert!((psnr(&a, &b, None) - 20.0).abs() < 1e-3);
        assert_eq!(psnr(&a, &a, None), f64::INFINITY);
        let mask: Vec<bool> = (0..256).map(|i| i % 16 < 4).collect();
        assert!((psnr(&a, &b, Some(&mask)) - 20.0).abs() < 1e-3);
    }

    #[test]
    fn ssim_is_one_for_equal_images_and_falls_with_damage() {
        let a = image(48, 40, |x, y| ((x * 7 + y * 13) % 17) as f32 / 17.0);
        assert!((ssim(&a, &a, None) - 1.0).abs() < 1e-6);
        let noisy =
            image(48, 40, |x, y| ((x * 7 + y * 13) % 17) as f32 / 17.0 + if (x + y) % 2 == 0 { 0.05 } else { -0.05 });
        let blurred = image(48, 40, |_, _| 0.5);
        let s_noise = ssim(&a, &noisy, None);
        let s_flat = ssim(&a, &blurred, None);
        assert!(s_noise < 0.999 && s_noise > s_flat, "{s_noise} {s_flat}");
    }

    #[test]
    fn band_follows_depth_edges() {
        // A square of depth 10 on background.
        let (w, h) = (20u32, 20u32);
        let depth: Vec<f32> = (0..w * h)
            .map(|i| if (5..15).contains(&(i % w)) && (5..15).contains(&(i / w)) { 10.0 } else { f32::INFINITY })
            .collect();
        let band = silhouette_band(&depth, w, h, 2, 1.0);
        assert!(band[(10 * w + 5) as usize] && band[(10 * w + 3) as usize]);
        assert!(!band[(10 * w + 10) as usize], "the interior is not band");
        assert!(!band[0], "far background is not band");
    }
}
