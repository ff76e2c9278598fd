//! The coverage function of docs/method.md ("The shell and its opacity"): the fraction of the
//! lens that sees an atom, for a pixel whose pinhole ray passes the atom centre at lateral
//! distance `d`. shaders/optics.wgsl implements the same arithmetic.

use std::f32::consts::PI;

/// `A(d; r, c)`: area of the overlap of two discs of radii `r` (the atom) and `c` (the lens
/// cone's cross-section) whose centres are `d` apart.
pub fn disc_overlap(d: f32, r: f32, c: f32) -> f32 {
    disc_overlap_parts(d, r, c)[0]
}

/// `[A, S]`: the overlap's area and the area `S` of its part on the atom centre's side of the
/// common chord (the `c` disc's segment), so that the overlap's first moment along the offset,
/// about the atom centre, is `d S`: of the two segments the chord cuts, the atom's has moment
/// `(2/3) y^3` about the atom centre and the lens disc's `-(2/3) y^3 + d S` (y the half-chord),
/// and the `y^3` cancel. The mean normal's component along the offset is then `u S / A`
/// (`optics::lens_average`). Each disc's half-angle at the chord is `asin(y / radius)` (or pi
/// less that where the chord passes beyond its centre): `acos` of its cosine loses the angle as
/// the cosine nears 1 (a small lens disc at the rim), where `S / A` needs it. The arithmetic of
/// shaders/optics.wgsl `disc_overlap_parts`.
pub fn disc_overlap_parts(d: f32, r: f32, c: f32) -> [f32; 2] {
    if d >= r + c {
        return [0.0, 0.0];
    }
    if d <= (r - c).abs() {
        let m = r.min(c);
        return [PI * m * m, if c < r { PI * c * c } else { 0.0 }];
    }
    let k = ((-d + r + c) * (d + r - c) * (d - r + c) * (d + r + c)).max(0.0).sqrt();
    let y = k / (2.0 * d);
    let (to_chord_r, to_chord_c) = (d * d + r * r - c * c, d * d + c * c - r * r);
    let half = |radius: f32, to_chord: f32| {
        let angle = (y / radius).min(1.0).asin();
        if to_chord >= 0.0 { angle } else { PI - angle }
    };
    let (half_r, half_c) = (half(r, to_chord_r), half(c, to_chord_c));
    let segment = c * c * half_c - to_chord_c * y / (2.0 * d);
    [r * r * half_r + c * c * half_c - 0.5 * k, segment]
}

/// Below this ratio of circle of confusion to atom radius, an atom counts as sharp (the
/// overlap formula loses precision there, and the ring is far below a pixel anyway). The
/// shaders get it as its inverse, the shader def `SHARP_COC_INVERSE`.
pub const SHARP_COC_RATIO: f32 = 1.0 / SHARP_COC_INVERSE as f32;

/// `1 / SHARP_COC_RATIO`, a whole number so that it can be a shader def.
pub const SHARP_COC_INVERSE: u32 = 1000;

/// `alpha(d) = A(d; r, c) / (pi c^2)`; the opaque sphere (1 inside, 0 outside) as `c -> 0`.
pub fn lens_coverage(d: f32, r: f32, c: f32) -> f32 {
    if c <= SHARP_COC_RATIO * r {
        return if d < r { 1.0 } else { 0.0 };
    }
    (disc_overlap(d, r, c) / (PI * c * c)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The overlap by brute force: points of a fine grid inside both discs.
    fn numeric_overlap(d: f32, r: f32, c: f32) -> f32 {
        let n = 1200;
        let extent = r.max(c);
        let step = 2.0 * extent / n as f32;
        let mut inside = 0u32;
        for i in 0..n {
            for j in 0..n {
                let x = -extent + (i as f32 + 0.5) * step;
                let y = -extent + (j as f32 + 0.5) * step;
                let in_lens = x * x + y * y < c * c;
                let in_atom = (x - d) * (x - d) + y * y < r * r;
                inside += (in_lens && in_atom) as u32;
            }
        }
        inside as f32 * step * step
    }

    #[test]
    fn overlap_matches_numeric_integration() {
        for (d, r, c) in [(0.5, 1.0, 1.0), (1.2, 1.0, 0.6), (2.5, 1.0, 2.0), (0.2, 1.0, 3.0), (3.9, 1.0, 3.0)] {
            let exact = disc_overlap(d, r, c);
            let numeric = numeric_overlap(d, r, c);
            assert!(
                (exact - numeric).abs() < 2e-3 * (PI * r.min(c).powi(2)),
                "d={d} r={r} c={c}: {exact} vs {numeric}"
            );
        }
    }

    /// `d S` is the overlap's first moment along the offset, about the atom centre.
    #[test]
    fn the_lens_segment_gives_the_overlaps_first_moment() {
        for (d, r, c) in
            [(0.5, 1.0, 1.0), (1.2, 1.0, 0.6), (2.5, 1.0, 2.0), (0.2, 1.0, 3.0), (0.3, 1.0, 0.4), (1.9, 1.0, 1.0)]
        {
            let n = 1600;
            let extent = r + c;
            let step = 2.0 * extent as f64 / n as f64;
            let mut moment = 0.0f64;
            for i in 0..n {
                for j in 0..n {
                    let x = -extent as f64 + (i as f64 + 0.5) * step;
                    let y = -extent as f64 + (j as f64 + 0.5) * step;
                    let in_lens = (x - d as f64).powi(2) + y * y < (c * c) as f64;
                    let in_atom = x * x + y * y < (r * r) as f64;
                    if in_lens && in_atom {
                        moment += x * step * step;
                    }
                }
            }
            let [_, segment] = disc_overlap_parts(d, r, c);
            let exact = d as f64 * segment as f64;
            assert!((exact - moment).abs() < 3e-3 * (PI * r * r) as f64, "d={d} r={r} c={c}: {exact} vs {moment}");
        }
    }

    #[test]
    fn coverage_integrates_to_the_atom_area() {
        let r = 1.0;
        for c in [0.05, 0.5, 1.0, 2.0, 4.0, 10.0] {
            let outer = r + c;
            let steps = 20000;
            let dd = outer / steps as f32;
            let integral: f32 = (0..steps)
                .map(|i| {
                    let d = (i as f32 + 0.5) * dd;
                    lens_coverage(d, r, c) * 2.0 * PI * d * dd
                })
                .sum();
            assert!((integral - PI * r * r).abs() < 2e-3 * PI, "c={c}: {integral}");
        }
    }

    #[test]
    fn plateau_and_the_documented_values() {
        let r = 1.0;
        for c in [2.0f32, 4.0] {
            assert!((lens_coverage(0.3 * (c - r), r, c) - (r / c).powi(2)).abs() < 1e-5);
        }
        assert!((lens_coverage(0.0, 1.0, 2.0) - 0.25).abs() < 1e-6);
        assert!((lens_coverage(0.0, 1.0, 4.0) - 0.0625).abs() < 1e-6);
        // c = r: alpha at d / (r + c) = 0, .25, .5, .75, .9
        let expected = [1.0, 0.685, 0.391, 0.144, 0.037];
        for (f, e) in [0.0, 0.25, 0.5, 0.75, 0.9].iter().zip(expected) {
            assert!((lens_coverage(f * 2.0, 1.0, 1.0) - e).abs() < 1e-3, "{f}");
        }
        // While c <= r the centre disc d <= r - c stays fully opaque.
        assert_eq!(lens_coverage(0.49, 1.0, 0.5), 1.0);
    }

    #[test]
    fn zero_blur_is_the_sharp_sphere() {
        assert_eq!(lens_coverage(0.999, 1.0, 0.0), 1.0);
        assert_eq!(lens_coverage(1.001, 1.0, 0.0), 0.0);
        assert_eq!(lens_coverage(0.5, 1.0, 1e-6), 1.0);
    }
}
