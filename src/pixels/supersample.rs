//! Antialiasing by supersampling: an image rendered at N x N samples per pixel is filtered
//! down with a box filter in linear light (averaging sRGB bytes would darken every edge), as
//! ChimeraX's `save ... supersample N` does. Plain Rust.

use crate::pixels::quality::{linear_to_srgb8, srgb8_to_linear_table};

/// The most samples per pixel side accepted.
pub const MAX_SUPERSAMPLE: u32 = 8;

/// The `width` x `height` sRGB image (4 bytes a pixel) of an image `factor` times larger on
/// each side: each pixel the linear mean of its `factor` x `factor` block. Alpha is averaged
/// as it is.
pub fn downsample_srgb8(rgba: &[u8], width: u32, height: u32, factor: u32) -> Vec<u8> {
    let (w, h, n) = (width as usize, height as usize, factor as usize);
    assert_eq!(rgba.len(), 4 * w * n * h * n, "a {width}x{height} image sampled {factor} x {factor}");
    let lut = srgb8_to_linear_table();
    let weight = 1.0 / (n * n) as f32;
    let mut out = vec![0u8; 4 * w * h];
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            for sy in 0..n {
                let row = (y * n + sy) * w * n;
                for sx in 0..n {
                    let p = &rgba[4 * (row + x * n + sx)..][..4];
                    for k in 0..3 {
                        sum[k] += lut[p[k] as usize];
                    }
                    sum[3] += p[3] as f32;
                }
            }
            let o = &mut out[4 * (y * w + x)..][..4];
            for k in 0..3 {
                o[k] = linear_to_srgb8(sum[k] * weight);
            }
            o[3] = (sum[3] * weight).round() as u8;
        }
    }
    out
}

/// The depth buffer to go with [`downsample_srgb8`]: each pixel the nearest of its block
/// (reverse-Z: the largest).
pub fn downsample_depth(depth: &[f32], width: u32, height: u32, factor: u32) -> Vec<f32> {
    let (w, h, n) = (width as usize, height as usize, factor as usize);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (0..n * n).map(|s| depth[(y * n + s / n) * w * n + x * n + s % n]).fold(0.0, f32::max)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_half_covered_is_half_as_bright_in_linear_light() {
        // 2x2 samples: two white, two black, per pixel.
        let mut big = Vec::new();
        for _row in 0..2 {
            big.extend([255, 255, 255, 255, 0, 0, 0, 255]);
        }
        let small = downsample_srgb8(&big, 1, 1, 2);
        // Linear 0.5 is sRGB 188, not the 128 that averaging the bytes would give.
        assert_eq!(small, vec![188, 188, 188, 255]);
        assert_eq!(downsample_srgb8(&big, 2, 2, 1), big, "factor 1 is the identity");
    }

    #[test]
    fn depth_keeps_the_nearest_sample() {
        let depth = [0.1, 0.5, 0.0, 0.2, 0.3, 0.3, 0.3, 0.3];
        assert_eq!(downsample_depth(&depth, 2, 1, 2), vec![0.5, 0.3]);
    }
}
