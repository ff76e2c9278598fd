//! Where labels go on the image: each beside its anchor's projection, moved apart where two
//! would overlap (a greedy placement over a few candidate spots, nearest label first, as
//! map labelling's point-feature placement does).

use glam::Vec2;

/// A rectangle on the image, pixels from the top left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Top-left corner.
    pub min: Vec2,
    /// Bottom-right corner.
    pub max: Vec2,
}

impl Rect {
    /// The rectangle of `size` whose centre is `centre`.
    pub fn centred(centre: Vec2, size: Vec2) -> Self {
        Self { min: centre - size * 0.5, max: centre + size * 0.5 }
    }

    /// Its centre.
    pub fn centre(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }

    fn overlaps(&self, other: &Rect) -> bool {
        self.min.x < other.max.x && other.min.x < self.max.x && self.min.y < other.max.y && other.min.y < self.max.y
    }

    fn inside(&self, size: Vec2) -> bool {
        self.min.x >= 0.0 && self.min.y >= 0.0 && self.max.x <= size.x && self.max.y <= size.y
    }
}

/// One label to place: where its anchor projects and how big its box is, pixels.
#[derive(Clone, Copy, Debug)]
pub struct Wanted {
    /// The anchor's projection.
    pub anchor: Vec2,
    /// The label's box (text and halo).
    pub size: Vec2,
}

/// The spots tried around an anchor, in order of preference, as (x, y) multiples of the box's
/// half size plus a gap: above, below, nudged a sixth of its width either way, beside it,
/// the diagonals, then one box further up or down. The first six keep the box's centre
/// within about a text height of the anchor.
const SPOTS: [(f32, f32); 14] = [
    (0.0, -1.0),
    (0.0, 1.0),
    (0.3, -1.0),
    (-0.3, -1.0),
    (0.3, 1.0),
    (-0.3, 1.0),
    (1.0, 0.0),
    (-1.0, 0.0),
    (1.0, -1.0),
    (-1.0, -1.0),
    (1.0, 1.0),
    (-1.0, 1.0),
    (0.0, -3.0),
    (0.0, 3.0),
];

/// Places `labels` (in order of priority, nearest the viewer first) on an image of
/// `image_size`, `gap` pixels clear of their anchors: each takes the first spot that overlaps
/// no label placed before it and stays on the image, or its first spot where none does.
pub fn place(labels: &[Wanted], image_size: Vec2, gap: f32) -> Vec<Rect> {
    let mut placed: Vec<Rect> = Vec::with_capacity(labels.len());
    for label in labels {
        let half = label.size * 0.5 + Vec2::splat(gap);
        let spot = |&(x, y): &(f32, f32)| {
            let offset = Vec2::new(x * half.x, y * half.y);
            Rect::centred(label.anchor + offset, label.size)
        };
        let free = SPOTS.iter().map(spot).find(|r| r.inside(image_size) && placed.iter().all(|p| !p.overlaps(r)));
        placed.push(free.unwrap_or_else(|| spot(&SPOTS[0])));
    }
    placed
}
