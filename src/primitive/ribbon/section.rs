//! A ribbon segment's section and how the GPU reads it.

use glam::Vec3;

/// A flat ribbon segment as the GPU and picking ray-cast it (ribbon.wgsl): a rounded
/// cone flattened along its thin axis `normal` to `thinness` (thickness over width) and along
/// its length as much, tapering from one node's half-width to the other's, with half-ellipsoid
/// ends or, at an arrow head's base, a flat first end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RibbonSection {
    /// The thin axis, unit, perpendicular to the segment.
    pub normal: Vec3,
    /// Thickness over width, (0, 1].
    pub thinness: f32,
    /// The first end is a flat face.
    pub flat_start: bool,
    /// Whether the bond before it and the bond after it (in the drawn bonds' order) are the
    /// ribbon segments it joins at its ends, whose shading normals it blends into there.
    pub joins: [bool; 2],
}

impl RibbonSection {
    /// The thinness is packed in this many steps (ribbon.wgsl `RIBBON_THINNESS_STEPS`),
    /// in the low bits of the packed word's last byte.
    pub const THINNESS_STEPS: u32 = 31;
    /// The top bits of that byte: joins the previous bond (`RIBBON_JOINS_PREVIOUS`), the next
    /// (`RIBBON_JOINS_NEXT`), a flat first end (`RIBBON_FLAT_START`).
    pub const JOINS_PREVIOUS: u32 = 0x20;
    /// See [`Self::JOINS_PREVIOUS`].
    pub const JOINS_NEXT: u32 = 0x40;
    /// See [`Self::JOINS_PREVIOUS`].
    pub const FLAT_START: u32 = 0x80;
    // The steps are their own mask, below the flags.
    const _MASK: () =
        assert!((Self::THINNESS_STEPS + 1).is_power_of_two() && Self::THINNESS_STEPS < Self::JOINS_PREVIOUS);

    /// As the GPU reads it (`GpuSegment::section`): the thin axis as three signed bytes (snorm8,
    /// `unpack4x8snorm`), then the thinness in [`Self::THINNESS_STEPS`] (at least one: 0 is a
    /// round bond) with the flags.
    pub fn pack(self) -> u32 {
        let byte = |v: f32| (((v.clamp(-1.0, 1.0) * 127.0).round() as i8) as u8) as u32;
        let steps = Self::THINNESS_STEPS as f32;
        let thinness = ((self.thinness * steps).round() as u32).clamp(1, Self::THINNESS_STEPS);
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        let flags = flag(self.flat_start, Self::FLAT_START)
            | flag(self.joins[0], Self::JOINS_PREVIOUS)
            | flag(self.joins[1], Self::JOINS_NEXT);
        byte(self.normal.x) | byte(self.normal.y) << 8 | byte(self.normal.z) << 16 | (thinness | flags) << 24
    }

    /// The section a packed word holds, as the GPU reads it (None: a round bond). The normal
    /// is left as the bytes give it; the shapes make it perpendicular to their axis.
    pub fn unpack(packed: u32) -> Option<RibbonSection> {
        let last = packed >> 24;
        let thinness = last & Self::THINNESS_STEPS;
        let byte = |shift: u32| (((packed >> shift) as u8 as i8) as f32 / 127.0).max(-1.0);
        (thinness != 0).then(|| RibbonSection {
            normal: Vec3::new(byte(0), byte(8), byte(16)),
            thinness: thinness as f32 / Self::THINNESS_STEPS as f32,
            flat_start: last & Self::FLAT_START != 0,
            joins: [last & Self::JOINS_PREVIOUS != 0, last & Self::JOINS_NEXT != 0],
        })
    }
}
