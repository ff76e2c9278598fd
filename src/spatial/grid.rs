//! A uniform grid over spheres, built in linear time by a counting sort, for the neighbour
//! searches of ambient occlusion and bond perception. The spheres are copied in cell order, so
//! that those near a place are a few contiguous runs of memory (one per row of cells the ball
//! around it crosses), read without jumping about.

use glam::{IVec3, Vec3, Vec4};
use std::ops::ControlFlow;

/// A uniform grid over spheres, for their neighbours within a radius.
pub struct Grid {
    origin: Vec3,
    cell_size: f32,
    dims: IVec3,
    /// `starts[c]..starts[c + 1]` are cell c's entries of `spheres` and `indices`.
    starts: Vec<u32>,
    /// The spheres (centre xyz, radius w) in cell order, and the index each had.
    pub spheres: Vec<Vec4>,
    /// Sphere indices in cell order.
    pub indices: Vec<u32>,
}

/// Cells per axis at most: a few points spread over kilometres (a broken file) must not
/// allocate a grid the size of the space between them.
const MAX_CELLS_PER_AXIS: i32 = 1024;

impl Grid {
    /// Grids `spheres` by centre in cells of at least `cell_size` Å (larger when they spread so
    /// far that the cell count would pass `MAX_CELLS_PER_AXIS` per axis, or a few per sphere).
    /// Spheres with a non-finite centre or radius are left out.
    pub fn new(spheres: &[Vec4], cell_size: f32) -> Self {
        let finite = |s: &&Vec4| s.is_finite();
        let (lo, hi, count) =
            spheres.iter().filter(finite).fold((Vec3::INFINITY, Vec3::NEG_INFINITY, 0usize), |(lo, hi, n), s| {
                (lo.min(s.truncate()), hi.max(s.truncate()), n + 1)
            });
        let mut grid = Self {
            origin: if count == 0 { Vec3::ZERO } else { lo },
            cell_size: 1.0,
            dims: IVec3::ONE,
            starts: Vec::new(),
            spheres: Vec::new(),
            indices: Vec::new(),
        };
        if count > 0 {
            let extent = (hi - lo).max(Vec3::splat(1.0e-3));
            // At most about 4 cells per sphere overall, so memory stays linear in them.
            let budget = (4 * count).max(64) as f32;
            grid.cell_size = cell_size
                .max(extent.max_element() / MAX_CELLS_PER_AXIS as f32)
                .max((extent.element_product() / budget).cbrt());
            grid.dims = (extent / grid.cell_size).floor().as_ivec3() + IVec3::ONE;
        }
        let cells: Vec<Option<u32>> =
            spheres.iter().map(|s| s.is_finite().then(|| grid.cell_index(grid.cell_of(s.truncate())))).collect();
        let mut starts = vec![0u32; grid.cell_count() + 1];
        for &c in cells.iter().flatten() {
            starts[c as usize + 1] += 1;
        }
        for c in 0..grid.cell_count() {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        grid.spheres = vec![Vec4::ZERO; count];
        grid.indices = vec![0; count];
        for (i, c) in cells.iter().enumerate() {
            if let Some(c) = c {
                let slot = fill[*c as usize] as usize;
                grid.spheres[slot] = spheres[i];
                grid.indices[slot] = i as u32;
                fill[*c as usize] += 1;
            }
        }
        grid.starts = starts;
        grid
    }

    /// Cells per axis.
    pub fn dims(&self) -> IVec3 {
        self.dims
    }

    /// A cell's edge, Å.
    pub fn cell_size(&self) -> f32 {
        self.cell_size
    }

    /// Slots of `spheres` in cells `x` of row (`y`, `z`), in cell order: one contiguous run.
    pub fn row_slots(&self, y: i32, z: i32, x: std::ops::RangeInclusive<i32>) -> std::ops::Range<usize> {
        let row = self.cell_index(IVec3::new(0, y, z)) as usize;
        self.starts[row + *x.start() as usize] as usize..self.starts[row + *x.end() as usize + 1] as usize
    }

    /// Slots of `spheres` in cell `cell` (by [`Self::cell_index`]).
    pub fn cell_slots(&self, cell: usize) -> std::ops::Range<usize> {
        self.starts[cell] as usize..self.starts[cell + 1] as usize
    }

    /// The cell whose index is `cell`.
    pub fn cell_at(&self, cell: usize) -> IVec3 {
        let (x, y) = (self.dims.x as usize, self.dims.y as usize);
        IVec3::new((cell % x) as i32, (cell / x % y) as i32, (cell / (x * y)) as i32)
    }

    /// How many cells, from the first, hold only slots before `slot` (cells are in slot order).
    pub fn cells_before(&self, slot: usize) -> usize {
        self.starts[1..].partition_point(|&end| end as usize <= slot)
    }

    /// Cells in the grid.
    pub fn cell_count(&self) -> usize {
        (self.dims.x * self.dims.y * self.dims.z) as usize
    }

    /// The cell holding `p`, clamped into the grid.
    fn cell_of(&self, p: Vec3) -> IVec3 {
        ((p - self.origin) / self.cell_size).floor().as_ivec3().clamp(IVec3::ZERO, self.dims - IVec3::ONE)
    }

    /// Cell `c`'s index: x fastest, then y, then z, so a row's cells are consecutive.
    pub fn cell_index(&self, c: IVec3) -> u32 {
        (c.x + self.dims.x * (c.y + self.dims.y * c.z)) as u32
    }

    /// Runs of `spheres` that together hold every sphere whose centre is within `reach` of
    /// `p` (and some a little farther): per row of cells, the cells the ball can reach, until
    /// `visit` breaks. Each run comes with its first slot, so `indices[first..]` names them.
    pub fn near(&self, p: Vec3, reach: f32, mut visit: impl FnMut(&[Vec4], usize) -> ControlFlow<()>) {
        let lo = self.cell_of(p - Vec3::splat(reach));
        let hi = self.cell_of(p + Vec3::splat(reach));
        let local = (p - self.origin) / self.cell_size;
        let reach_cells = reach / self.cell_size;
        // Distance (in cells) from p to the nearest point of cell span [c, c + 1] on one axis.
        let gap = |x: f32, c: i32| (c as f32 - x).max(x - (c + 1) as f32).max(0.0);
        for z in lo.z..=hi.z {
            let dz = gap(local.z, z);
            for y in lo.y..=hi.y {
                let dy = gap(local.y, y);
                let left = reach_cells * reach_cells - dy * dy - dz * dz;
                if left < 0.0 {
                    continue;
                }
                let half = left.sqrt();
                let first = ((local.x - half).floor() as i32).max(lo.x);
                let last = ((local.x + half).floor() as i32).min(hi.x);
                if first > last {
                    continue;
                }
                let row = self.cell_index(IVec3::new(0, y, z)) as usize;
                let (a, b) =
                    (self.starts[row + first as usize] as usize, self.starts[row + last as usize + 1] as usize);
                if a < b && visit(&self.spheres[a..b], a).is_break() {
                    return;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_finds_every_sphere_within_reach_and_each_once() {
        let spheres: Vec<Vec4> = (0..500)
            .map(|i| {
                let f = i as f32;
                Vec4::new((f * 0.37).sin() * 9.0, (f * 0.71).cos() * 7.0, (f * 0.13).sin() * 11.0, 1.0 + f * 1e-3)
            })
            .collect();
        let grid = Grid::new(&spheres, 2.0);
        for (k, s) in spheres.iter().enumerate().step_by(7) {
            let p = s.truncate();
            let mut found = Vec::new();
            grid.near(p, 3.5, |run, _| {
                found.extend(
                    run.iter().filter(|o| o.truncate().distance(p) < 3.5).map(|o| ((o.w - 1.0) * 1e3).round() as u32),
                );
                ControlFlow::Continue(())
            });
            found.sort();
            let expected: Vec<u32> =
                (0..spheres.len() as u32).filter(|&j| spheres[j as usize].truncate().distance(p) < 3.5).collect();
            assert_eq!(found, expected, "sphere {k}");
        }
        assert!(grid.indices.iter().enumerate().all(|(slot, &i)| grid.spheres[slot] == spheres[i as usize]));
        // Cells by index tile the slots in order.
        let mut next = 0;
        for cell in 0..grid.cell_count() {
            assert_eq!(grid.cell_index(grid.cell_at(cell)) as usize, cell);
            let slots = grid.cell_slots(cell);
            assert_eq!(slots.start, next);
            next = slots.end;
            if !slots.is_empty() {
                assert!(grid.cells_before(slots.start) <= cell && grid.cells_before(slots.end) > cell, "{cell}");
            }
        }
        assert_eq!(next, grid.spheres.len());
    }

    #[test]
    fn far_flung_and_broken_spheres_keep_the_grid_small() {
        let spheres = [
            Vec4::new(0.0, 0.0, 0.0, 1.0),
            Vec4::new(1.0e9, 1.0e9, 1.0e9, 1.0),
            Vec4::splat(f32::NAN),
            Vec4::new(f32::INFINITY, 0.0, 0.0, 1.0),
        ];
        let grid = Grid::new(&spheres, 1.0);
        assert!(grid.cell_count() <= 64 * 4);
        assert_eq!(grid.spheres.len(), 2, "non-finite spheres are left out");
        let mut seen = 0;
        grid.near(Vec3::ZERO, 1.0, |run, _| {
            seen += run.len();
            ControlFlow::Continue(())
        });
        assert_eq!(seen, 1);
    }
}
