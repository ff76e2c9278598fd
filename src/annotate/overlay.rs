//! Labels and distance lines drawn over a finished image, crisp (after the depth of field, as
//! ChimeraX and PyMOL draw their 2D labels): text with a soft halo in the background's
//! opposite, dashed lines with their length. Composited "over" in linear light, as the image's
//! other layers are.

use super::layout::{Rect, Wanted, place};
use super::text::{Mask, TextPainter};
use crate::pixels::quality::{linear_to_srgb8, srgb8_to_linear_table};
use glam::Vec2;
use image::RgbaImage;

/// A label where its anchor projects.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenLabel {
    /// What it says.
    pub text: String,
    /// The anchor's projection, pixels from the top left.
    pub anchor: Vec2,
    /// The anchor's view depth, Å: nearer labels are placed first.
    pub depth: f32,
}

/// A distance's line between its ends' projections, and its caption.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenLine {
    /// The ends, pixels from the top left.
    pub ends: [Vec2; 2],
    /// Its length, as written (`2.9 Å`).
    pub caption: String,
}

/// The text size for an image `height` pixels tall: 1/32 of it (34 px at 1080 lines), so that
/// a 4K render's labels are as sharp as its atoms.
pub fn text_pixels(height: f32) -> f32 {
    (height / 32.0).max(11.0)
}

/// The width of the halo around text and lines, for text of `px`.
pub fn halo_width(px: f32) -> f32 {
    (px / 7.0).max(1.0)
}

/// A distance line's dashes and gaps, in line widths.
pub const DASH_WIDTHS: [f32; 2] = [3.0, 2.0];

/// A dashed line's width for text of `px`.
pub fn line_width(px: f32) -> f32 {
    (px / 10.0).max(1.5)
}

/// The colours of the overlay on a background: light text and a dark halo on a dark one, dark
/// on light, so that it reads as well on black as on white; lines in gold (PyMOL's and
/// ChimeraX's dashes), darker on light backgrounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    /// Text, sRGB.
    pub text: [u8; 3],
    /// The halo around text and lines.
    pub halo: [u8; 3],
    /// Distance lines.
    pub line: [u8; 3],
}

impl Palette {
    /// The palette for an sRGB `background` (by its Rec. 709 luma).
    pub fn for_background(background: [u8; 3]) -> Self {
        match luma(background) > 140.0 {
            true => Palette { text: [0, 0, 0], halo: [255, 255, 255], line: [176, 112, 0] },
            false => Palette { text: [255, 255, 255], halo: [0, 0, 0], line: [255, 214, 40] },
        }
    }
}

/// An sRGB colour's Rec. 709 luma, 0-255.
fn luma(rgb: [u8; 3]) -> f32 {
    let [r, g, b] = rgb.map(f32::from);
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

/// The texts to draw and their boxes: the labels (nearest first) and then each line's caption
/// beside its midpoint, kept apart by [`place`]. `measure` gives a text's box, pixels.
pub fn arrange(
    labels: &[ScreenLabel],
    lines: &[ScreenLine],
    image_size: Vec2,
    gap: f32,
    measure: impl Fn(&str) -> Vec2,
) -> Vec<(String, Rect)> {
    let mut order: Vec<&ScreenLabel> = labels.iter().collect();
    order.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    let texts: Vec<(&str, Vec2)> = order
        .iter()
        .map(|l| (l.text.as_str(), l.anchor))
        .chain(lines.iter().map(|l| (l.caption.as_str(), (l.ends[0] + l.ends[1]) * 0.5)))
        .collect();
    let wanted: Vec<Wanted> = texts.iter().map(|&(t, anchor)| Wanted { anchor, size: measure(t) }).collect();
    let boxes = place(&wanted, image_size, gap);
    texts.into_iter().map(|(t, _)| t.to_string()).zip(boxes).collect()
}

/// Draws `labels` and `lines` over `image` in `palette`'s colours.
pub fn draw(
    image: &mut RgbaImage,
    painter: &TextPainter,
    labels: &[ScreenLabel],
    lines: &[ScreenLine],
    palette: Palette,
) {
    let px = text_pixels(image.height() as f32);
    let halo = halo_width(px);
    let pad = halo.ceil() as usize + 1;
    let width = line_width(px);
    for line in lines {
        dashed_line(image, line.ends, width, halo, palette);
    }
    let size = Vec2::new(image.width() as f32, image.height() as f32);
    let measure = |t: &str| {
        let (w, h) = painter.measure(t, px);
        Vec2::new(w, h) + Vec2::splat(2.0 * pad as f32)
    };
    for (text, rect) in arrange(labels, lines, size, px * 0.2, measure) {
        // Ubuntu Light, emboldened by a fortieth of its size: a regular weight that reads at
        // a glance over a busy image (and that OCR reads, where the light face's 0 and 5
        // read as O and S).
        let mask = painter.rasterize(&text, px, pad).grown(px / 40.0);
        let origin = (rect.min.x.round() as i64, rect.min.y.round() as i64);
        paint(image, &mask.grown(halo).softened(), origin, palette.halo, 1.0);
        paint(image, &mask, origin, palette.text, 1.0);
    }
}

/// A gold dashed line with a soft halo: capsule dashes of `width`, [`DASH_WIDTHS`] on and off,
/// from the first end.
fn dashed_line(image: &mut RgbaImage, ends: [Vec2; 2], width: f32, halo: f32, palette: Palette) {
    let [a, b] = ends;
    let length = a.distance(b);
    if length < 1e-3 || !length.is_finite() {
        return;
    }
    let dir = (b - a) / length;
    let (on, period) = (DASH_WIDTHS[0] * width, (DASH_WIDTHS[0] + DASH_WIDTHS[1]) * width);
    let r = width * 0.5;
    // The distance from a point to the nearest dash: the capsule of the dash its projection
    // falls in or next to.
    let to_dash = |p: Vec2| {
        let s = (p - a).dot(dir);
        let k = (s / period).floor();
        [k - 1.0, k, k + 1.0]
            .into_iter()
            .map(|k| {
                let (s0, s1) = ((k * period).max(0.0), (k * period + on).min(length));
                if s1 < s0 {
                    return f32::INFINITY;
                }
                p.distance(a + dir * s.clamp(s0, s1))
            })
            .fold(f32::INFINITY, f32::min)
    };
    let reach = r + halo + 1.0;
    let (lo, hi) = (a.min(b) - Vec2::splat(reach), a.max(b) + Vec2::splat(reach));
    let (w, h) = (image.width() as i64, image.height() as i64);
    for y in (lo.y.floor() as i64).max(0)..(hi.y.ceil() as i64).min(h) {
        for x in (lo.x.floor() as i64).max(0)..(hi.x.ceil() as i64).min(w) {
            let d = to_dash(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let outer = (r + halo + 0.5 - d).clamp(0.0, 1.0) * 0.7;
            let inner = (r + 0.5 - d).clamp(0.0, 1.0);
            blend(image, x as u32, y as u32, palette.halo, outer);
            blend(image, x as u32, y as u32, palette.line, inner);
        }
    }
}

/// `mask` in `color` at `opacity`, its top-left corner at `origin`.
fn paint(image: &mut RgbaImage, mask: &Mask, origin: (i64, i64), color: [u8; 3], opacity: f32) {
    for y in 0..mask.height {
        for x in 0..mask.width {
            let (ix, iy) = (origin.0 + x as i64, origin.1 + y as i64);
            if ix < 0 || iy < 0 || ix >= image.width() as i64 || iy >= image.height() as i64 {
                continue;
            }
            blend(image, ix as u32, iy as u32, color, perceived(mask.coverage[y * mask.width + x], color) * opacity);
        }
    }
}

/// Coverage mapped so that ink blended in linear light has the weight it has blended in sRGB
/// values, as text renderers draw it (linear blending alone thins dark text on light and
/// thickens light text on dark): with sRGB ≈ linear^(1/2.2), dark ink over light takes
/// 1 − (1 − α)^2.2 and light ink over dark α^2.2, both exact at 0 and 1.
fn perceived(alpha: f32, color: [u8; 3]) -> f32 {
    match luma(color) > 127.5 {
        true => alpha.powf(2.2),
        false => 1.0 - (1.0 - alpha).powf(2.2),
    }
}

/// Straight-alpha "over" of `color` at coverage `alpha` onto the pixel, in linear light (the
/// rule every image layer follows, so that a transparent image with labels composited over a
/// colour is the image with labels rendered on it).
fn blend(image: &mut RgbaImage, x: u32, y: u32, color: [u8; 3], alpha: f32) {
    if alpha <= 0.0 {
        return;
    }
    let lut = srgb8_to_linear_table();
    let pixel = image.get_pixel_mut(x, y);
    let below = pixel[3] as f32 / 255.0;
    let out = alpha + below * (1.0 - alpha);
    for c in 0..3 {
        let value = (lut[color[c] as usize] * alpha + lut[pixel[c] as usize] * below * (1.0 - alpha)) / out.max(1e-6);
        pixel[c] = linear_to_srgb8(value);
    }
    pixel[3] = (out * 255.0).round() as u8;
}
