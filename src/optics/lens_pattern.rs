//! Fixed lens sample patterns on the unit disc, shared by the accumulation reference (and
//! later the lens-mask mode): a Fibonacci (golden-angle) spiral, the low-discrepancy disc
//! pattern of docs/method.md ("The reference").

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
}
