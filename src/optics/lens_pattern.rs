//! Fixed lens sample patterns on the unit disc, shared by the accumulation reference and the
//! lens-mask mode: a Fibonacci (golden-angle) spiral, the low-discrepancy disc pattern of
//! docs/method.md ("The reference"); and how lens-mask indexes it (a grid of cells, the
//! pattern's convex hull).

use glam::Vec2;

const GOLDEN_ANGLE: f32 = 2.399_963_2;

/// `n` points of a Fibonacci spiral on the unit disc (equal area per point: radius
/// `sqrt((i + 0.5) / n)`), listed so that every prefix is spread over the whole disc
/// (bit-reversed index order when `n` is a power of two), for progressive accumulation.
pub fn fibonacci_disc(n: usize) -> Vec<Vec2> {
    let point = |i: usize| {
        let radius = ((i as f32 + 0.5) / n as f32).sqrt();
        let angle = i as f32 * GOLDEN_ANGLE;
        Vec2::new(angle.cos(), angle.sin()) * radius
    };
    if n.is_power_of_two() && n > 1 {
        let bits = n.trailing_zeros();
        (0..n).map(|i| point(i.reverse_bits() >> (usize::BITS - bits))).collect()
    } else {
        (0..n).map(point).collect()
    }
}

/// Cells per side of the lens-mask mode's grid over the lens, [-1, 1]^2 (shaders get it as the
/// shader def `LENS_MASK_GRID`): a fragment tests only the samples of the cells its atom's
/// lens-space disc touches.
pub const LENS_GRID: usize = 16;

/// The lens points' indices sorted by the grid cell over [-1, 1]^2 they fall in (row by row),
/// and where each cell's points start (one entry more than cells).
pub fn lens_grid(points: &[Vec2]) -> (Vec<usize>, Vec<u32>) {
    let cell = |p: Vec2| {
        let c =
            ((p + Vec2::ONE) * 0.5 * LENS_GRID as f32).floor().clamp(Vec2::ZERO, Vec2::splat(LENS_GRID as f32 - 1.0));
        c.y as usize * LENS_GRID + c.x as usize
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by_key(|&i| cell(points[i]));
    let mut starts = vec![0u32; LENS_GRID * LENS_GRID + 1];
    for &i in &order {
        starts[cell(points[i]) + 1] += 1;
    }
    for i in 1..starts.len() {
        starts[i] += starts[i - 1];
    }
    (order, starts)
}

/// The points of `points` on their convex hull (Andrew's monotone chain), counter-clockwise.
pub fn convex_hull(points: &[[f32; 2]]) -> Vec<[f32; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.partial_cmp(b).expect("lens points are finite"));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let turns_left =
        |o: [f32; 2], a: [f32; 2], b: [f32; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]) > 0.0;
    let mut hull: Vec<[f32; 2]> = Vec::with_capacity(2 * sorted.len());
    for pass in [sorted.clone(), sorted.into_iter().rev().collect()] {
        let start = hull.len();
        for p in pass {
            while hull.len() >= start + 2 && !turns_left(hull[hull.len() - 2], hull[hull.len() - 1], p) {
                hull.pop();
            }
            hull.push(p);
        }
        // Each chain's last point starts the other.
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_cover_the_disc_evenly() {
        let points = fibonacci_disc(256);
        assert_eq!(points.len(), 256);
        assert!(points.iter().all(|p| p.length() <= 1.0));
        let mean = points.iter().copied().sum::<Vec2>() / 256.0;
        assert!(mean.length() < 0.02, "centred: {mean}");
        // Equal area: a quarter of the points inside radius 1/2.
        let inner = points.iter().filter(|p| p.length() < 0.5).count();
        assert!((60..=68).contains(&inner), "{inner}");
        // Every prefix reaches across the disc.
        let prefix = &points[..8];
        assert!(prefix.iter().any(|p| p.length() > 0.7) && prefix.iter().any(|p| p.length() < 0.4));
        let mut sorted = points.clone();
        sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        sorted.dedup();
        assert_eq!(sorted.len(), 256, "a permutation, no repeats");
    }

    #[test]
    fn the_hull_holds_every_lens_point() {
        for n in [1, 2, 16, 64, 256] {
            let points: Vec<[f32; 2]> = fibonacci_disc(n).iter().map(|p| p.to_array()).collect();
            let hull = convex_hull(&points);
            assert!(hull.len() <= n && (n < 3 || hull.len() >= 3), "{n} points: hull of {}", hull.len());
            for p in &points {
                // Inside or on every counter-clockwise edge.
                for (i, a) in hull.iter().enumerate() {
                    let b = hull[(i + 1) % hull.len()];
                    let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                    assert!(hull.len() < 3 || cross >= -1e-6, "{n} points: {p:?} outside edge {i}");
                }
            }
            if n >= 64 {
                // The spiral's outer ring, not every point.
                assert!(hull.len() < n / 3, "{n} points: hull of {}", hull.len());
            }
        }
    }

    #[test]
    fn the_lens_grid_keeps_every_point_and_indexes_its_cells() {
        let points = fibonacci_disc(64);
        let (order, starts) = lens_grid(&points);
        let sorted: Vec<[f32; 2]> = order.iter().map(|&i| points[i].to_array()).collect();
        let cells = LENS_GRID * LENS_GRID;
        assert_eq!((sorted.len(), starts.len(), *starts.last().unwrap()), (64, cells + 1, 64));
        for cell in 0..cells {
            for p in &sorted[starts[cell] as usize..starts[cell + 1] as usize] {
                let c = ((Vec2::from(*p) + Vec2::ONE) * 0.5 * LENS_GRID as f32).floor();
                assert_eq!(c.y as usize * LENS_GRID + c.x as usize, cell);
            }
        }
        let mut a: Vec<[u32; 2]> = points.iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect();
        let mut b: Vec<[u32; 2]> = sorted.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
        a.sort();
        b.sort();
        assert_eq!(a, b, "the same lens points as the reference");
    }
}
