//! Transparent backgrounds by difference matting: the same image rendered on black and on white
//! gives each pixel's coverage and colour exactly, in every depth-of-field mode, since every
//! mode composites what it draws over the background linearly in linear light: a pixel on
//! background colour c is P + (1 − A) c (P its premultiplied colour, A its coverage). So
//! A = 1 − (W − B) and P = B, in linear light; the straight colour is P / A. Plain Rust.

use crate::pixels::quality::{linear_to_srgb8, srgb8_to_linear_table};

/// The straight-alpha sRGB image (4 bytes a pixel) of the two opaque renders of one frame, on
/// black and on white (4 bytes a pixel each, alpha ignored). Coverage is one less the mean over
/// the three channels of what the white background added, and never less than the colour on
/// black; a pixel with none is (0, 0, 0, 0).
pub fn matte_srgb8(on_black: &[u8], on_white: &[u8]) -> Vec<u8> {
    assert_eq!(on_black.len(), on_white.len(), "two renders of one frame");
    let lut = srgb8_to_linear_table();
    let mut out = vec![0u8; on_black.len()];
    for ((o, b), w) in out.chunks_exact_mut(4).zip(on_black.chunks_exact(4)).zip(on_white.chunks_exact(4)) {
        let added: f32 = (0..3).map(|k| lut[w[k] as usize] - lut[b[k] as usize]).sum::<f32>() / 3.0;
        // Near white one sRGB level spans 0.009 in linear light, so a faint glow reads as no
        // coverage on white while black shows it; a straight colour is at most 1, so the
        // coverage is at least the premultiplied colour's largest channel.
        let floor = (0..3).map(|k| lut[b[k] as usize]).fold(0.0f32, f32::max);
        // Stored in 8 bits: rounded, but never below the floor rounded up, so that a faint
        // glow keeps some alpha and the colour over it stays at most 1 (composited over black,
        // the pixel is then the render on black).
        let a8 = ((1.0 - added).clamp(0.0, 1.0) * 255.0).round().max((floor * 255.0 - 1e-3).ceil()).min(255.0) as u8;
        if a8 == 0 {
            continue;
        }
        let alpha = a8 as f32 / 255.0;
        for k in 0..3 {
            o[k] = linear_to_srgb8((lut[b[k] as usize] / alpha).min(1.0));
        }
        o[3] = a8;
    }
    out
}

/// A straight-alpha sRGB image composited over an opaque sRGB `background`, in linear light
/// (the rule [`matte_srgb8`] inverts, and the opaque renders follow), alpha 255.
pub fn over_srgb8(rgba: &[u8], background: [u8; 3]) -> Vec<u8> {
    let lut = srgb8_to_linear_table();
    let mut out = rgba.to_vec();
    for o in out.chunks_exact_mut(4) {
        let alpha = o[3] as f32 / 255.0;
        for k in 0..3 {
            let v = lut[o[k] as usize] * alpha + lut[background[k] as usize] * (1.0 - alpha);
            o[k] = linear_to_srgb8(v);
        }
        o[3] = 255;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_covered_pixel_comes_back_as_its_colour_at_half_alpha_and_composites_back() {
        let lut = srgb8_to_linear_table();
        // A pixel half covered by pure red (linear 1, 0, 0): on black (0.5, 0, 0), on white
        // (1, 0.5, 0.5), in linear light.
        let enc = |v: f32| linear_to_srgb8(v);
        let black = [enc(0.5), 0, 0, 255, 0, 0, 0, 255];
        let white = [255, enc(0.5), enc(0.5), 255, 255, 255, 255, 255];
        let matte = matte_srgb8(&black, &white);
        assert!(matte[0] >= 253, "red, to the rounding of its 8-bit alpha: {matte:?}");
        assert!((matte[3] as f32 / 255.0 - 0.5).abs() < 0.01, "{matte:?}");
        assert_eq!(&matte[4..], &[0, 0, 0, 0], "nothing drawn: transparent");
        // Over grey it is what a render on grey would be: 0.5 red + 0.5 grey.
        let grey = over_srgb8(&matte, [128, 128, 128]);
        let g = lut[128];
        assert!(
            (lut[grey[0] as usize] - (0.5 + 0.5 * g)).abs() < 0.01 && (lut[grey[1] as usize] - 0.5 * g).abs() < 0.01
        );
        assert_eq!(&grey[4..], &[128, 128, 128, 255]);
    }
}
