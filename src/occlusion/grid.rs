//! A uniform grid over points, built in linear time by a counting sort: every point's index
//! is listed once, grouped by cell, so that the points near a place are a few contiguous runs.

use glam::{IVec3, Vec3};

pub struct Grid {
    origin: Vec3,
    cell_size: f32,
    dims: IVec3,
    /// `starts[c]..starts[c + 1]` are cell c's entries of `points`.
    starts: Vec<u32>,
    points: Vec<u32>,
}

/// Cells per axis at most: a few points spread over kilometres (a broken file) must not
/// allocate a grid the size of the space between them.
const MAX_CELLS_PER_AXIS: i32 = 1024;

impl Grid {
    /// Grids `points` in cells of at least `cell_size` Å (larger when the points spread so far
    /// that the cell count would pass [`MAX_CELLS_PER_AXIS`] per axis, or a few cells per point).
    pub fn new(points: impl Iterator<Item = Vec3> + Clone, cell_size: f32) -> Self {
        let (lo, hi, count) = points
            .clone()
            .filter(|p| p.is_finite())
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY, 0usize), |(lo, hi, n), p| (lo.min(p), hi.max(p), n + 1));
        if count == 0 {
            return Self { origin: Vec3::ZERO, cell_size: 1.0, dims: IVec3::ONE, starts: vec![0, 0], points: Vec::new() };
        }
        let extent = (hi - lo).max(Vec3::splat(1.0e-3));
        // At most about 4 cells per point overall, so memory stays linear in the points.
        let budget = (4 * count).max(64) as f32;
        let cell_size =
            cell_size.max(extent.max_element() / MAX_CELLS_PER_AXIS as f32).max((extent.element_product() / budget).cbrt());
        let dims = (extent / cell_size).floor().as_ivec3() + IVec3::ONE;
        let mut grid = Self { origin: lo, cell_size, dims, starts: Vec::new(), points: Vec::new() };
        let cells: Vec<u32> = points.map(|p| grid.cell_index(grid.cell_of(p))).collect();
        let mut starts = vec![0u32; grid.cell_count() + 1];
        for &c in &cells {
            starts[c as usize + 1] += 1;
        }
        for c in 0..grid.cell_count() {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut sorted = vec![0u32; cells.len()];
        for (i, &c) in cells.iter().enumerate() {
            sorted[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        grid.starts = starts;
        grid.points = sorted;
        grid
    }

    fn cell_count(&self) -> usize {
        (self.dims.x * self.dims.y * self.dims.z) as usize
    }

    /// The cell holding `p` (clamped into the grid; a non-finite point goes to cell 0).
    fn cell_of(&self, p: Vec3) -> IVec3 {
        let c = ((p - self.origin) / self.cell_size).floor();
        if !c.is_finite() {
            return IVec3::ZERO;
        }
        c.as_ivec3().clamp(IVec3::ZERO, self.dims - IVec3::ONE)
    }

    fn cell_index(&self, c: IVec3) -> u32 {
        (c.x + self.dims.x * (c.y + self.dims.y * c.z)) as u32
    }

    /// Every point in the cells that a ball of radius `reach` around `p` touches (a superset
    /// of the points within `reach`), cell run by cell run.
    pub fn near(&self, p: Vec3, reach: f32) -> impl Iterator<Item = u32> + '_ {
        let lo = self.cell_of(p - Vec3::splat(reach));
        let hi = self.cell_of(p + Vec3::splat(reach));
        (lo.z..=hi.z).flat_map(move |z| {
            (lo.y..=hi.y).flat_map(move |y| {
                let row = self.cell_index(IVec3::new(0, y, z)) as usize;
                let (first, last) = (row + lo.x as usize, row + hi.x as usize);
                self.points[self.starts[first] as usize..self.starts[last + 1] as usize].iter().copied()
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_finds_every_point_within_reach_and_each_once() {
        let points: Vec<Vec3> = (0..500)
            .map(|i| {
                let f = i as f32;
                Vec3::new((f * 0.37).sin() * 9.0, (f * 0.71).cos() * 7.0, (f * 0.13).sin() * 11.0)
            })
            .collect();
        let grid = Grid::new(points.iter().copied(), 2.0);
        for (k, &p) in points.iter().enumerate().step_by(7) {
            let mut found: Vec<u32> = grid.near(p, 3.5).filter(|&j| points[j as usize].distance(p) < 3.5).collect();
            found.sort();
            let expected: Vec<u32> = (0..points.len() as u32).filter(|&j| points[j as usize].distance(p) < 3.5).collect();
            assert_eq!(found, expected, "point {k}");
        }
    }

    #[test]
    fn far_flung_and_broken_points_keep_the_grid_small() {
        let points = [Vec3::ZERO, Vec3::splat(1.0e9), Vec3::NAN, Vec3::new(f32::INFINITY, 0.0, 0.0)];
        let grid = Grid::new(points.iter().copied(), 1.0);
        assert!(grid.cell_count() <= 64 * 4);
        assert!(grid.near(Vec3::ZERO, 1.0).any(|j| j == 0));
    }
}
