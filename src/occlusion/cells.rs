//! The spheres as the occlusion's vector lanes read them: their centres and radii as columns in
//! the grid's cell order ([`Columns`]), and each grid cell's moments ([`CellMoments`]): what its
//! spheres block, seen from far enough, is what spheres of their mean size at their centroid
//! block.

use crate::spatial::Grid;
use glam::{Vec3, Vec4};
use wide::{CmpLt, f32x8, i32x8};

/// Lanes of [`f32x8`].
pub const LANES: usize = 8;

/// The lane mask of the first `count` lanes (all of them from eight on).
#[inline(always)]
pub fn first_lanes(count: usize) -> f32x8 {
    lane_numbers().cmp_lt(f32x8::splat(count as f32))
}

/// 0, 1, ... 7, a lane each.
#[inline(always)]
pub fn lane_numbers() -> f32x8 {
    f32x8::from_i32x8(i32x8::new([0, 1, 2, 3, 4, 5, 6, 7]))
}

/// Eight values of `column` from `start` (the columns are padded past their end).
#[inline(always)]
fn lane(column: &[f32], start: usize) -> f32x8 {
    f32x8::new(column[start..start + LANES].try_into().expect("eight lanes"))
}

/// Spheres as four columns (centre x, y, z and radius), padded by a whole batch of lanes.
pub struct Columns {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    w: Vec<f32>,
}

impl Columns {
    pub fn from_spheres(spheres: &[Vec4]) -> Self {
        let column = |axis: usize| spheres.iter().map(|s| s[axis]).chain([0.0; LANES]).collect();
        Self { x: column(0), y: column(1), z: column(2), w: column(3) }
    }

    /// The eight spheres from `start` on: centres and radii (past the end, the padding).
    #[inline(always)]
    pub fn lanes_at(&self, start: usize) -> ([f32x8; 3], f32x8) {
        ([lane(&self.x, start), lane(&self.y, start), lane(&self.z, start)], lane(&self.w, start))
    }
}

/// Per grid cell, by cell index: the centroid of its spheres' centres, the sum of their squared
/// radii (what they block is r_j² over the squared distance, summed) and their root mean square
/// radius (the size of an atom taken as standing at the centroid). Empty cells block nothing.
pub struct CellMoments {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    squared_radii: Vec<f32>,
    pub rms_radius: Vec<f32>,
}

impl CellMoments {
    pub fn new(grid: &Grid) -> Self {
        let cells = grid.cell_count() + LANES;
        let mut m = Self {
            x: vec![0.0; cells],
            y: vec![0.0; cells],
            z: vec![0.0; cells],
            squared_radii: vec![0.0; cells],
            rms_radius: vec![0.0; cells],
        };
        for c in 0..grid.cell_count() {
            let spheres = &grid.spheres[grid.cell_slots(c)];
            if spheres.is_empty() {
                continue;
            }
            let n = spheres.len() as f32;
            let centroid = spheres.iter().map(|s| s.truncate()).sum::<Vec3>() / n;
            let squared: f32 = spheres.iter().map(|s| s.w * s.w).sum();
            (m.x[c], m.y[c], m.z[c]) = (centroid.x, centroid.y, centroid.z);
            (m.squared_radii[c], m.rms_radius[c]) = (squared, (squared / n).sqrt());
        }
        m
    }

    /// Cell `c`'s centroid.
    pub fn centroid(&self, c: usize) -> Vec3 {
        Vec3::new(self.x[c], self.y[c], self.z[c])
    }

    /// The eight cells from `start` on: centroids and sums of squared radii.
    #[inline(always)]
    pub fn lanes_at(&self, start: usize) -> ([f32x8; 3], f32x8) {
        ([lane(&self.x, start), lane(&self.y, start), lane(&self.z, start)], lane(&self.squared_radii, start))
    }
}
