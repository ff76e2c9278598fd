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

/// "Bond coverage": the part of a unit disc on the near side (`x < h`) of a line at signed
/// distance `h` from its centre, `(pi - acos h + h sqrt(1 - h^2)) / pi` (0 below -1, 1 above 1).
/// shaders/optics.wgsl `disc_part_below`.
pub fn disc_part_below(h: f32) -> f32 {
    let x = h.clamp(-1.0, 1.0);
    (PI - x.acos() + x * (1.0 - x * x).sqrt()) / PI
}

/// The part of a lens disc of radius `c` between two parallel lines at signed distances
/// `low < high` from its centre.
pub fn disc_part_between(low: f32, high: f32, c: f32) -> f32 {
    disc_part_below(high / c) - disc_part_below(low / c)
}

/// The lens coverage of a bond (docs/method.md "Bonds"): a band of half-width `w` (the bond
/// radius) from axial position `start` to `end`, seen by a pixel whose pinhole ray passes its
/// axis at lateral distance `d` and axial position `s`, blurred by a lens disc of radius `c`.
/// Across the band the lens sees the disc's part between the band's edges; along it, the part
/// between the ends, the axial distances foreshortened by `sin_angle` (the sine of the angle
/// between the axis and the ray). Exact far from the ends; at an end the product of the two
/// parts stands for the disc's part in the corner. Each factor integrates to the band's
/// width or length, so the blurred bond keeps its area.
pub fn bond_coverage(d: f32, s: f32, w: f32, start: f32, end: f32, sin_angle: f32, c: f32) -> f32 {
    let across = disc_part_between(d - w, d + w, c);
    let along = disc_part_between((start - s) * sin_angle, (end - s) * sin_angle, c);
    across * along
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_blurred_bond_keeps_its_area_and_its_middle() {
        // The disc's parts: halves, the whole, nothing.
        assert!((disc_part_below(0.0) - 0.5).abs() < 1e-6);
        assert_eq!((disc_part_below(1.5), disc_part_below(-3.0)), (1.0, 0.0));
        // By brute force: a fine grid over the lens disc, the points inside the band and ends.
        let (w, start, end, sin_angle, c) = (0.15f32, 0.4f32, 2.4f32, 0.8f32, 0.35f32);
        let numeric = |d: f32, s: f32| {
            let n = 400;
            let (mut inside, mut total) = (0u32, 0u32);
            for i in 0..n {
                for j in 0..n {
                    let (x, y) = ((i as f32 + 0.5) / n as f32 * 2.0 - 1.0, (j as f32 + 0.5) / n as f32 * 2.0 - 1.0);
                    if x * x + y * y < 1.0 {
                        total += 1;
                        let (across, along) = (d + x * c, s * sin_angle + y * c);
                        inside += (across.abs() < w && along > start * sin_angle && along < end * sin_angle) as u32;
                    }
                }
            }
            inside as f32 / total as f32
        };
        // Far from the ends (more than c along the axis) the product is exact.
        for d in [0.0, 0.1, 0.3, 0.45] {
            let (exact, ours) = (numeric(d, 1.4), bond_coverage(d, 1.4, w, start, end, sin_angle, c));
            assert!((exact - ours).abs() < 0.01, "d {d}: {exact} against {ours}");
        }
        // At an end, the product stands in for the corner within a few per cent of the lens.
        for (d, s) in [(0.0, 0.4), (0.1, 0.3), (0.2, 2.5)] {
            let (exact, ours) = (numeric(d, s), bond_coverage(d, s, w, start, end, sin_angle, c));
            assert!((exact - ours).abs() < 0.04, "d {d} s {s}: {exact} against {ours}");
        }
        // The image integral (over the plane across the ray, axial distances foreshortened)
        // equals the sharp band's area 2 w (end - start) sin.
        let step = 0.005;
        let mut integral = 0.0f64;
        for i in 0..400 {
            for k in 0..600 {
                let (d, along) = (-1.0 + (i as f32 + 0.5) * step, -0.5 + (k as f32 + 0.5) * step);
                integral += bond_coverage(d, along / sin_angle, w, start, end, sin_angle, c) as f64;
            }
        }
        let sharp = 2.0 * w * (end - start) * sin_angle;
        assert!((integral * (step * step) as f64 / sharp as f64 - 1.0).abs() < 1e-3, "{integral}");
    }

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
