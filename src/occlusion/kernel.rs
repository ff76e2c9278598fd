//! What the neighbours of an atom block, eight at a time in the CPU's vector lanes: each
//! neighbour one by one near the atom ([`near_sums`]), cells by their moments farther off
//! ([`far_sums`]).

use super::cells::{CellMoments, Columns, LANES, first_lanes, lane_numbers};
use crate::spatial::Grid;
use glam::{IVec3, Vec3};
use wide::{CmpGt, f32x8};

/// The blocked fractions Σ β_j and their directions Σ β_j u_j.
#[derive(Clone, Copy, Default)]
pub struct Sums {
    pub blocked: f32,
    pub towards: Vec3,
}

impl std::ops::Add for Sums {
    type Output = Sums;
    fn add(self, other: Sums) -> Sums {
        Sums { blocked: self.blocked + other.blocked, towards: self.towards + other.towards }
    }
}

/// [`Sums`] a lane each, added up at the end.
struct LaneSums {
    blocked: f32x8,
    towards: [f32x8; 3],
}

impl LaneSums {
    fn new() -> Self {
        Self { blocked: f32x8::ZERO, towards: [f32x8::ZERO; 3] }
    }

    /// Adds blocked fractions `beta` of neighbours `offset` away at `inverse_distance`.
    #[inline(always)]
    fn add(&mut self, beta: f32x8, offset: [f32x8; 3], inverse_distance: f32x8) {
        self.blocked += beta;
        let along = beta * inverse_distance;
        for (sum, o) in self.towards.iter_mut().zip(offset) {
            *sum += along * o;
        }
    }

    fn total(&self) -> Sums {
        let [x, y, z] = self.towards.map(f32x8::reduce_add);
        Sums { blocked: self.blocked.reduce_add(), towards: Vec3::new(x, y, z) }
    }
}

/// The offsets of `centres` from `from`, and their distance and its inverse.
#[inline(always)]
fn offsets(centres: [f32x8; 3], from: [f32x8; 3]) -> ([f32x8; 3], f32x8, f32x8) {
    let offset = [centres[0] - from[0], centres[1] - from[1], centres[2] - from[2]];
    let d2 = (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]).fast_max(f32x8::splat(1.0e-12));
    let inverse = d2.recip_sqrt();
    (offset, d2 * inverse, inverse)
}

/// Spheres in one run of a near row at most: real structures hold about a dozen in three
/// cells, and a broken file's heap of thousands in a few Å is seen in part, in bounded time.
const MAX_NEAR_RUN: usize = 64;

/// What the spheres of the 27 cells about `home` (the cell of `sphere`) block at `sphere`'s
/// surface, one by one. Neighbour j at distance d is seen from the surface point facing it at
/// q = d − r: β = sin² of the tangent cone's radius, r_j² / q², or where the tangent point lies
/// past the rays' reach L (q² > L² + r_j²) the cap the ray's end cuts, cos = (L² + q² − r_j²) /
/// (2 L q) (the sphere's nearest point is in reach while q < L + r_j). A neighbour that overlaps
/// the atom buries the point facing it; the points it leaves exposed see it low on their
/// horizon, where the cosine weight is small, so it counts nothing (fitted: counting it at any
/// weight lowered the correlation with ray casting).
pub fn near_sums(sphere: glam::Vec4, home: IVec3, grid: &Grid, columns: &Columns, reach: f32) -> Sums {
    let from = [sphere.x, sphere.y, sphere.z].map(f32x8::splat);
    let r = f32x8::splat(sphere.w);
    let (reach2, half_inverse_reach) = (f32x8::splat(reach * reach), f32x8::splat(0.5 / reach));
    let mut sums = LaneSums::new();
    let dims = grid.dims();
    for z in (home.z - 1).max(0)..=(home.z + 1).min(dims.z - 1) {
        for y in (home.y - 1).max(0)..=(home.y + 1).min(dims.y - 1) {
            let run = grid.row_slots(y, z, (home.x - 1).max(0)..=(home.x + 1).min(dims.x - 1));
            let end = run.end.min(run.start + MAX_NEAR_RUN);
            for start in (run.start..end).step_by(LANES) {
                let (centres, r_j) = columns.lanes_at(start);
                let (offset, d, inverse_d) = offsets(centres, from);
                let q = d - r;
                let (q2, r2) = (q * q, r_j * r_j);
                let inverse_q = q.recip();
                let tangent = r2 * inverse_q * inverse_q;
                let cos = (reach2 + q2 - r2) * inverse_q * half_inverse_reach;
                let clipped = (f32x8::ONE - cos * cos).fast_max(f32x8::ZERO);
                let beta = q2.cmp_gt(reach2 + r2).blend(clipped, tangent).fast_min(f32x8::ONE);
                // The atom itself (d = 0) and its overlapping neighbours (q <= r_j) count nothing.
                let counted = first_lanes(end - start) & q.cmp_gt(r_j);
                sums.add(counted.blend(beta, f32x8::ZERO), offset, inverse_d);
            }
        }
    }
    sums.total()
}

/// The rows of cells (offsets dy, dz from the home cell, and how far either way in x) that hold
/// every cell some atom of the home cell reaches: the ball of the reach about the home cell.
pub struct FarRows(Vec<(i32, i32, i32)>);

impl FarRows {
    pub fn new(grid: &Grid, reach: f32, r_max: f32) -> Self {
        // In cells: r + L + r_j at most, at most 3 by the grid's cell size.
        let ball = (reach + 2.0 * r_max) / grid.cell_size();
        let k = ball.ceil() as i32;
        // The gap (in cells) between the home cell and a cell `o` cells off, on one axis.
        let gap = |o: i32| (o.abs() - 1).max(0) as f32;
        let mut rows = Vec::new();
        for dz in -k..=k {
            for dy in -k..=k {
                let left = ball * ball - gap(dy).powi(2) - gap(dz).powi(2);
                if left >= 0.0 {
                    rows.push((dy, dz, (left.sqrt().ceil() as i32 + 1).min(k)));
                }
            }
        }
        Self(rows)
    }
}

/// The rays' reach plus a typical atom's radius (Å): where a cell's moments stop blocking.
const FAR_FADE_ANGSTROM: f32 = 1.5;

/// What the cells in reach of `home`, but outside the 27 about it, block at the surface of an
/// atom of the home cell's mean size at its centroid: each cell as spheres of squared radii
/// Σ r_j² at its centroid, β = Σ r_j² / q² (the tangent cone, small at these distances), fading
/// to nothing over the last [`FAR_FADE_ANGSTROM`] of the reach as the rays' ends cut the caps.
/// Shared by every atom of the cell.
pub fn far_sums(home: IVec3, grid: &Grid, moments: &CellMoments, rows: &FarRows, reach: f32) -> Sums {
    let c = grid.cell_index(home) as usize;
    let from = moments.centroid(c).to_array().map(f32x8::splat);
    let r = f32x8::splat(moments.rms_radius[c]);
    let fade_end = f32x8::splat(reach + FAR_FADE_ANGSTROM);
    let mut sums = LaneSums::new();
    let dims = grid.dims();
    for &(dy, dz, half) in &rows.0 {
        let (y, z) = (home.y + dy, home.z + dz);
        if y < 0 || y >= dims.y || z < 0 || z >= dims.z {
            continue;
        }
        let (x0, x1) = ((home.x - half).max(0), (home.x + half).min(dims.x - 1));
        let row = grid.cell_index(IVec3::new(0, y, z)) as usize;
        let (start, end) = (row + x0 as usize, row + x1 as usize + 1);
        for first in (start..end).step_by(LANES) {
            let mut counted = first_lanes(end - first);
            if dy.abs() <= 1 && dz.abs() <= 1 {
                // The near cells are counted one sphere at a time.
                let x = lane_numbers() + f32x8::splat((first - row) as f32 - home.x as f32);
                counted &= x.abs().cmp_gt(f32x8::splat(1.5));
            }
            let (centroids, squared_radii) = moments.lanes_at(first);
            let (offset, d, inverse_d) = offsets(centroids, from);
            let q = (d - r).fast_max(f32x8::splat(0.5));
            let inverse_q = q.recip();
            let fade =
                ((fade_end - q) * f32x8::splat(1.0 / FAR_FADE_ANGSTROM)).fast_max(f32x8::ZERO).fast_min(f32x8::ONE);
            let beta = squared_radii * inverse_q * inverse_q * fade;
            sums.add(counted.blend(beta, f32x8::ZERO), offset, inverse_d);
        }
    }
    sums.total()
}
