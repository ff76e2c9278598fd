//! Directions as bits: a fixed set of [`DIRECTIONS`] unit vectors spread evenly over the
//! sphere (a Fibonacci lattice), and a table that answers, for any cap of directions (an axis
//! and an angular radius), which of them it holds, as one 128-bit mask. Blocking a cap is
//! then one table read and one OR, whatever its size, which is what makes occlusion by a
//! hundred neighbours per atom cheap.

use glam::{Vec2, Vec3};
use std::f32::consts::PI;
use std::sync::OnceLock;

/// Directions sampled per atom: the bits of a mask.
pub const DIRECTIONS: usize = 128;
/// One bit per direction of [`CapTable::directions`].
pub type Mask = u128;

/// Axis cells per side of the octahedral map, and angular radii from 0 to π, in the table.
const AXIS_CELLS: usize = 24;
const RADII: usize = 48;

/// The directions a sphere blocks, tabulated by its direction and angular radius.
pub struct CapTable {
    /// The directions rays are cast in from a surface point.
    pub directions: [Vec3; DIRECTIONS],
    masks: Vec<Mask>,
}

/// The one table (built once, a few milliseconds; 3.5 MiB).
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

/// The octahedral map: a unit vector to a point of [0, 1]² (Cigolle et al. 2014).
fn octahedral_encode(v: Vec3) -> Vec2 {
    let p = v / (v.x.abs() + v.y.abs() + v.z.abs());
    let folded = if p.z < 0.0 {
        let sign = |x: f32| if x < 0.0 { -1.0 } else { 1.0 };
        Vec2::new((1.0 - p.y.abs()) * sign(p.x), (1.0 - p.x.abs()) * sign(p.y))
    } else {
        p.truncate()
    };
    folded * 0.5 + 0.5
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
                // Levels are even in sin(θ/2), nearly even in θ, and need no acos to look up.
                let half_sine = level as f32 / (RADII - 1) as f32;
                let cos_radius = 1.0 - 2.0 * half_sine * half_sine;
                masks.push(dots.iter().enumerate().filter(|(_, d)| **d > cos_radius).fold(0, |m, (k, _)| m | 1 << k));
            }
        }
        Self { directions, masks }
    }

    /// The directions within the cap about `axis` (any non-zero vector: only its direction
    /// counts, so callers need not normalise it) of all directions whose cosine to it exceeds
    /// `cos_radius`, to the table's resolution (axis to the nearest of its cells,
    /// radius to the nearest of its steps).
    pub fn cap(&self, axis: Vec3, cos_radius: f32) -> Mask {
        let e = octahedral_encode(axis) * AXIS_CELLS as f32;
        let (x, y) = ((e.x as usize).min(AXIS_CELLS - 1), (e.y as usize).min(AXIS_CELLS - 1));
        let half_sine = ((1.0 - cos_radius.clamp(-1.0, 1.0)) * 0.5).sqrt();
        let level = (half_sine * (RADII - 1) as f32 + 0.5) as usize;
        self.masks[(y * AXIS_CELLS + x) * RADII + level]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_octahedral_map_round_trips() {
        for k in 0..200 {
            let v = fibonacci(k, 200);
            assert!(octahedral_decode(octahedral_encode(v)).distance(v) < 1.0e-5, "{v}");
        }
    }

    #[test]
    fn a_cap_holds_the_directions_near_its_axis() {
        let table = cap_table();
        assert_eq!(table.cap(Vec3::Z, 1.0), 0, "an empty cap");
        assert_eq!(table.cap(Vec3::Z, -1.0), Mask::MAX, "the whole sphere");
        // A hemisphere holds half the directions, to a few of the lattice's.
        let half = table.cap(Vec3::new(0.3, -0.5, 0.8).normalize(), 0.0).count_ones() as i32;
        assert!((half - DIRECTIONS as i32 / 2).abs() <= 6, "{half}");
        // Every direction of a 40° cap is within 40° plus the table's resolution of its axis.
        let axis = Vec3::new(-0.6, 0.2, -0.7).normalize();
        let mask = table.cap(axis, 40f32.to_radians().cos());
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
