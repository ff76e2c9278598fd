//! Text as coverage masks, laid out and rasterized by `ab_glyph` in the Ubuntu Light face egui
//! embeds (so that the viewer's labels and a render's are one typeface).

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};

/// A coverage mask (0 to 1 a pixel), row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Coverage, `width * height`, top row first.
    pub coverage: Vec<f32>,
}

impl Mask {
    /// An empty mask.
    pub fn new(width: usize, height: usize) -> Self {
        Self { width, height, coverage: vec![0.0; width * height] }
    }

    /// Coverage at (x, y); 0 outside.
    pub fn at(&self, x: isize, y: isize) -> f32 {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return 0.0;
        }
        self.coverage[y as usize * self.width + x as usize]
    }

    /// The mask grown by `radius` pixels: a disc's maximum filter, its rim antialiased by how
    /// far past `radius` it reaches. Grown a little, thin strokes gain weight (emboldening);
    /// grown more and softened, the text gains a halo.
    pub fn grown(&self, radius: f32) -> Mask {
        let r = radius.ceil() as isize;
        let mut grown = Mask::new(self.width, self.height);
        for y in 0..self.height as isize {
            for x in 0..self.width as isize {
                let mut best = 0.0f32;
                for dy in -r..=r {
                    for dx in -r..=r {
                        let fall = (radius + 0.5 - ((dx * dx + dy * dy) as f32).sqrt()).clamp(0.0, 1.0);
                        best = best.max(self.at(x + dx, y + dy) * fall);
                    }
                }
                grown.coverage[y as usize * self.width + x as usize] = best;
            }
        }
        grown
    }

    /// The mask under a 3 x 3 box blur.
    pub fn softened(&self) -> Mask {
        let mut soft = Mask::new(self.width, self.height);
        for y in 0..self.height as isize {
            for x in 0..self.width as isize {
                let sum: f32 = (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| self.at(x + dx, y + dy))).sum();
                soft.coverage[y as usize * self.width + x as usize] = sum / 9.0;
            }
        }
        soft
    }
}

/// Lays out and rasterizes one line of text.
pub struct TextPainter {
    font: FontRef<'static>,
}

impl Default for TextPainter {
    fn default() -> Self {
        let font = FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("egui's embedded font parses");
        Self { font }
    }
}

impl TextPainter {
    /// The glyphs of `text` at `px` pixels an em, their origins on the baseline from x = 0,
    /// and the line's advance width and height (ascent less descent).
    fn layout(&self, text: &str, px: f32) -> (Vec<ab_glyph::Glyph>, f32, f32) {
        let scaled = self.font.as_scaled(PxScale::from(px));
        let mut glyphs = Vec::new();
        let mut x = 0.0;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                x += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(px, point(x, scaled.ascent())));
            x += scaled.h_advance(id);
            previous = Some(id);
        }
        (glyphs, x, scaled.ascent() - scaled.descent())
    }

    /// The size of `text`'s line box at `px`, pixels.
    pub fn measure(&self, text: &str, px: f32) -> (f32, f32) {
        let (_, width, height) = self.layout(text, px);
        (width, height)
    }

    /// `text` rasterized at `px` into a mask of its line box with `pad` pixels of margin all
    /// round (room for a halo).
    pub fn rasterize(&self, text: &str, px: f32, pad: usize) -> Mask {
        let (glyphs, width, height) = self.layout(text, px);
        let mut mask = Mask::new(width.ceil() as usize + 2 * pad, height.ceil() as usize + 2 * pad);
        for glyph in glyphs {
            let Some(outline) = self.font.outline_glyph(glyph) else { continue };
            let bounds = outline.px_bounds();
            outline.draw(|x, y, c| {
                let (x, y) = (
                    bounds.min.x as isize + x as isize + pad as isize,
                    bounds.min.y as isize + y as isize + pad as isize,
                );
                if x >= 0 && y >= 0 && (x as usize) < mask.width && (y as usize) < mask.height {
                    let i = y as usize * mask.width + x as usize;
                    mask.coverage[i] = (mask.coverage[i] + c).min(1.0);
                }
            });
        }
        mask
    }
}
