//! Interpolation through keyframes on the time axis: a cubic Hermite spline whose tangent at
//! each inner keyframe is the derivative of the parabola through it and its two neighbours
//! (Catmull-Rom with the keyframe times as knots), so the curve passes through every key, is
//! C1 in time across keys, and does not overshoot where keys are unevenly spaced. The ends
//! start and stop at rest. Plain Rust.

use glam::Vec3;

/// How a segment moves from its keyframe to the next.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Easing {
    /// Through the keys without stopping (C1 in time).
    #[default]
    Smooth,
    /// Eases out of and into the keys (stops at both ends of the segment).
    EaseInOut,
    /// Constant speed (and a kink at the keys).
    Linear,
}

/// `s` in 0..=1 eased in and out (smoothstep).
pub fn ease_in_out(s: f32) -> f32 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The tangent (value per second) at key `i` of `points` at `times`.
fn tangent(times: &[f32], points: &[Vec3], i: usize) -> Vec3 {
    if i == 0 || i + 1 >= points.len() {
        return Vec3::ZERO;
    }
    let (h0, h1) = (times[i] - times[i - 1], times[i + 1] - times[i]);
    let (d0, d1) = ((points[i] - points[i - 1]) / h0, (points[i + 1] - points[i]) / h1);
    (d0 * h1 + d1 * h0) / (h0 + h1)
}

/// The segment holding time `t` (clamped to the keys) and the fraction through it.
pub fn segment(times: &[f32], t: f32) -> (usize, f32) {
    let last = times.len() - 1;
    if last == 0 || t <= times[0] {
        return (0, 0.0);
    }
    if t >= times[last] {
        return (last.saturating_sub(1), 1.0);
    }
    let k = times.partition_point(|&key| key <= t) - 1;
    (k, (t - times[k]) / (times[k + 1] - times[k]))
}

/// The value at time `t` of keys `points` at strictly increasing `times`, each segment moving
/// by the easing of its first key.
pub fn interpolate(times: &[f32], points: &[Vec3], easings: &[Easing], t: f32) -> Vec3 {
    assert!(!times.is_empty() && times.len() == points.len() && easings.len() == points.len());
    if times.len() == 1 {
        return points[0];
    }
    let (k, s) = segment(times, t);
    let (p0, p1) = (points[k], points[k + 1]);
    match easings[k] {
        Easing::Linear => p0.lerp(p1, s),
        Easing::EaseInOut => p0.lerp(p1, ease_in_out(s)),
        Easing::Smooth => {
            let h = times[k + 1] - times[k];
            let (m0, m1) = (tangent(times, points, k) * h, tangent(times, points, k + 1) * h);
            let (s2, s3) = (s * s, s * s * s);
            p0 * (2.0 * s3 - 3.0 * s2 + 1.0) + m0 * (s3 - 2.0 * s2 + s) + p1 * (-2.0 * s3 + 3.0 * s2) + m1 * (s3 - s2)
        }
    }
}

/// A scalar through keys, eased between each pair (focus distances, apertures, frames).
pub fn interpolate_scalar(times: &[f32], values: &[f32], easings: &[Easing], t: f32) -> f32 {
    let points: Vec<Vec3> = values.iter().map(|&v| Vec3::new(v, 0.0, 0.0)).collect();
    interpolate(times, &points, easings, t).x
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIMES: [f32; 5] = [0.0, 1.0, 2.5, 3.0, 6.0];
    fn points() -> Vec<Vec3> {
        vec![
            Vec3::new(0.0, 0.0, 100.0),
            Vec3::new(50.0, 10.0, 80.0),
            Vec3::new(70.0, -20.0, 0.0),
            Vec3::new(60.0, -25.0, -30.0),
            Vec3::new(-40.0, 0.0, -90.0),
        ]
    }

    #[test]
    fn passes_through_every_key() {
        let easings = [Easing::Smooth; 5];
        for (t, p) in TIMES.iter().zip(points()) {
            assert!(interpolate(&TIMES, &points(), &easings, *t).distance(p) < 1e-4, "key at {t}");
        }
        assert_eq!(interpolate(&TIMES, &points(), &easings, -3.0), points()[0]);
        assert!(interpolate(&TIMES, &points(), &easings, 99.0).distance(points()[4]) < 1e-4);
    }

    #[test]
    fn is_c1_in_time_at_the_keys() {
        let easings = [Easing::Smooth; 5];
        let at = |t: f32| interpolate(&TIMES, &points(), &easings, t);
        let h = 1e-3;
        for &t in &TIMES[1..4] {
            let left = (at(t) - at(t - h)) / h;
            let right = (at(t + h) - at(t)) / h;
            assert!((left - right).length() < 0.05 * left.length().max(1.0), "kink at {t}: {left} vs {right}");
        }
        // Starts and ends at rest.
        assert!((at(h) - at(0.0)).length() / h < 0.5);
        assert!((at(6.0) - at(6.0 - h)).length() / h < 0.5);
    }

    #[test]
    fn easings_shape_their_segment() {
        let easings = [Easing::Linear, Easing::EaseInOut, Easing::Smooth, Easing::Smooth, Easing::Smooth];
        let mid = interpolate(&TIMES, &points(), &easings, 0.5);
        assert!(mid.distance(points()[0].lerp(points()[1], 0.5)) < 1e-4);
        let early = interpolate(&TIMES, &points(), &easings, 1.15);
        let expected = points()[1].lerp(points()[2], ease_in_out(0.1));
        assert!(early.distance(expected) < 1e-4);
        assert_eq!(interpolate_scalar(&[0.0, 2.0], &[10.0, 30.0], &[Easing::Linear; 2], 1.0), 20.0);
    }
}
