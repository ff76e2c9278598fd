//! Directions as bits: a fixed set of [`DIRECTIONS`] unit vectors spread evenly over the
//! sphere (a Fibonacci lattice), and a table that answers, for any cap of directions (an axis
//! and an angular radius up to 90°), which of them it holds, as one 128-bit mask. Blocking a
//! cap is then one table read and one OR, whatever its size, which is what makes occlusion by
//! a hundred neighbours per atom cheap; the entries of eight caps are worked out at once, in
//! the CPU's vector lanes ([`cap_entries`]).

use glam::{Vec2, Vec3};
use std::f32::consts::PI;
use std::sync::OnceLock;
use wide::{CmpLt, f32x8};

/// Directions sampled per atom: the bits of a mask.
pub const DIRECTIONS: usize = 128;
/// One bit per direction of [`CapTable::directions`].
pub type Mask = u128;

/// Axis cells per side of the octahedral map, and angular radii from 0 to 90° (even in their
/// sine, which a sphere's tangent cone gives without a square root and which resolves the
/// small caps of far neighbours finely), in the table.
const AXIS_CELLS: usize = 24;
const RADII: usize = 48;

/// The directions a sphere blocks, tabulated by its direction and angular radius.
pub struct CapTable {
    /// The directions rays are cast in from a surface point.
    pub directions: [Vec3; DIRECTIONS],
    masks: Vec<Mask>,
}

/// The one table (built once, a few milliseconds; 432 KiB, which a core's L2 cache holds).
pub fn cap_table() -> &'static CapTable {
    static TABLE: OnceLock<CapTable> = OnceLock::new();
    TABLE.get_or_init(CapTable::build)
}

/// Direction k of n on the Fibonacci lattice (golden-angle spiral, equal areas).
pub fn fibonacci(k: usize, n: usize) -> Vec3 {
    let z = 1.0 - (2.0 * k as f32 + 1.0) / n as f32;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = k as f32 * PI * (3.0 - 5.0f32.sqrt());
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

fn octahedral_decode(e: Vec2) -> Vec3 {
    let f = e * 2.0 - 1.0;
    let mut v = Vec3::new(f.x, f.y, 1.0 - f.x.abs() - f.y.abs());
    let t = (-v.z).max(0.0);
    v.x += if v.x >= 0.0 { -t } else { t };
    v.y += if v.y >= 0.0 { -t } else { t };
    v.normalize()
}

impl CapTable {
    fn build() -> Self {
        let directions = std::array::from_fn(|k| fibonacci(k, DIRECTIONS));
        let mut masks = Vec::with_capacity(AXIS_CELLS * AXIS_CELLS * RADII);
        for cell in 0..AXIS_CELLS * AXIS_CELLS {
            let (x, y) = (cell % AXIS_CELLS, cell / AXIS_CELLS);
            let axis = octahedral_decode((Vec2::new(x as f32, y as f32) + 0.5) / AXIS_CELLS as f32);
            let dots: Vec<f32> = directions.iter().map(|d| d.dot(axis)).collect();
            for level in 0..RADII {
                let sine = level as f32 / (RADII - 1) as f32;
                let cos_radius = (1.0 - sine * sine).max(0.0).sqrt();
                masks.push(dots.iter().enumerate().filter(|(_, d)| **d > cos_radius).fold(0, |m, (k, _)| m | 1 << k));
            }
        }
        masks.push(0);
        Self { directions, masks }
    }

    /// The mask of entry `index` ([`cap_entries`]; [`EMPTY`] holds no direction).
    #[inline(always)]
    pub fn mask(&self, index: u32) -> Mask {
        self.masks[index as usize]
    }
}

/// The table entry that holds no direction, after every cap's.
pub const EMPTY: u32 = (AXIS_CELLS * AXIS_CELLS * RADII) as u32;

/// Eight caps' entries of [`CapTable`]: the caps about `axis` (x, y and z of eight vectors,
/// any length but zero) of angular radius whose sine is `sine` (0 to 1). Floats, exact (the
/// entries number fewer than 2²⁴), to be converted once by the caller after it has chosen
/// between them and [`EMPTY`]. The axis goes through the octahedral map (Cigolle et al. 2014):
/// `p = v / |v|₁`, folded over for `z < 0`.
#[inline(always)]
pub fn cap_entries(axis: [f32x8; 3], sine: f32x8) -> f32x8 {
    let [x, y, z] = axis;
    let one = f32x8::ONE;
    let norm = one / (x.abs() + y.abs() + z.abs());
    let (px, py) = (x * norm, y * norm);
    let below = z.cmp_lt(f32x8::ZERO);
    let fold = |a: f32x8, b: f32x8| below.blend((one - b.abs()).copysign(a), a) * 0.5 + 0.5;
    let cell = |e: f32x8| {
        f32x8::from_i32x8((e * AXIS_CELLS as f32).fast_min(f32x8::splat(AXIS_CELLS as f32 - 0.5)).fast_trunc_int())
    };
    let level = f32x8::from_i32x8((sine.fast_min(one) * (RADII - 1) as f32 + 0.5).fast_trunc_int());
    (cell(fold(py, px)) * AXIS_CELLS as f32 + cell(fold(px, py))) * RADII as f32 + level
}

/// `v` in every lane, as the lane functions take a vector, for the tests.
#[cfg(test)]
pub(super) fn splat_lanes(v: Vec3) -> [f32x8; 3] {
    [f32x8::splat(v.x), f32x8::splat(v.y), f32x8::splat(v.z)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The directions within the cap about `axis` whose angular radius has sine `sine`, to the
    /// table's resolution, as the occlusion's vector lanes look them up.
    fn cap(table: &CapTable, axis: Vec3, sine: f32) -> Mask {
        table.mask(cap_entries(splat_lanes(axis), f32x8::splat(sine)).to_array()[0] as u32)
    }

    #[test]
    fn a_direction_falls_in_the_octahedral_cell_about_it() {
        for k in 0..200 {
            let v = fibonacci(k, 200);
            let entry = cap_entries(splat_lanes(v), f32x8::ZERO).to_array()[0] as usize;
            let cell = entry / RADII;
            let centre = (Vec2::new((cell % AXIS_CELLS) as f32, (cell / AXIS_CELLS) as f32) + 0.5) / AXIS_CELLS as f32;
            // A cell reaches at most about 10° from its centre (where the map stretches most).
            assert!(octahedral_decode(centre).angle_between(v) < 11f32.to_radians(), "{v}");
        }
    }

    #[test]
    fn a_cap_holds_the_directions_near_its_axis() {
        let table = cap_table();
        assert_eq!(cap(table, Vec3::Z, 0.0), 0, "an empty cap");
        // A hemisphere holds half the directions, to a few of the lattice's.
        let half = cap(table, Vec3::new(0.3, -0.5, 0.8).normalize(), 1.0).count_ones() as i32;
        assert!((half - DIRECTIONS as i32 / 2).abs() <= 6, "{half}");
        // Every direction of a 40° cap is within 40° plus the table's resolution of its axis.
        let axis = Vec3::new(-0.6, 0.2, -0.7).normalize();
        let mask = cap(table, axis, 40f32.to_radians().sin());
        for (k, d) in table.directions.iter().enumerate() {
            let angle = d.dot(axis).acos().to_degrees();
            if mask & 1 << k != 0 {
                assert!(angle < 40.0 + 5.0, "{angle}");
            } else {
                assert!(angle > 40.0 - 5.0, "{angle}");
            }
        }
    }
}
