// The optics of docs/method.md, as src/optics/ computes them on the CPU (keep the two alike).
#define_import_path molfocus::optics

const PI: f32 = 3.14159265358979;
// `SHARP_COC_RATIO` of src/optics/coverage.rs, from its inverse.
const SHARP_COC_RATIO: f32 = 1.0 / #{SHARP_COC_INVERSE}.0;

// "Thin-lens camera": radius of the circle of confusion in the plane at view depth `depth`,
// c(z) = a |z - z_f| / z_f.
fn coc_radius(depth: f32, focus_distance: f32, aperture_radius: f32) -> f32 {
    return aperture_radius * abs(depth - focus_distance) / focus_distance;
}

// "The shell and its opacity": the overlap of the atom's disc (radius r) and the lens cone's
// cross-section (radius c) whose centres are d apart, as (A, S): A(d; r, c) its area, and S the
// area of its part on the atom centre's side of the common chord (the lens disc's segment), so
// that the overlap's first moment along the offset, about the atom centre, is d S ("Lit
// shells"). Each disc's half-angle at the chord comes from the half-chord y (the kite's area
// over d) as asin(y / radius), or pi less that where the chord passes beyond the disc's centre:
// acos of the angle's cosine loses it as the cosine nears 1 (a small lens disc at the rim),
// where S / A needs it.
fn disc_overlap_parts(d: f32, r: f32, c: f32) -> vec2<f32> {
    if d >= r + c {
        return vec2<f32>(0.0);
    }
    if d <= abs(r - c) {
        // One disc inside the other: the lens disc whole (its moment d pi c^2), or the atom's.
        let m = min(r, c);
        return vec2<f32>(PI * m * m, select(0.0, PI * c * c, c < r));
    }
    let k = sqrt(max((-d + r + c) * (d + r - c) * (d - r + c) * (d + r + c), 0.0));
    let y = k / (2.0 * d);
    // Twice the distance from each centre to the chord, times d (its sign says which side).
    let to_chord_r = d * d + r * r - c * c;
    let to_chord_c = d * d + c * c - r * r;
    let asin_r = asin(min(y / r, 1.0));
    let asin_c = asin(min(y / c, 1.0));
    let half_r = select(PI - asin_r, asin_r, to_chord_r >= 0.0);
    let half_c = select(PI - asin_c, asin_c, to_chord_c >= 0.0);
    // The lens disc's segment: its sector less the triangle from its centre to the chord.
    let segment = c * c * half_c - to_chord_c * y / (2.0 * d);
    return vec2<f32>(r * r * half_r + c * c * half_c - 0.5 * k, segment);
}

// "Bond coverage": the part of a disc of radius 1 on the near side (x < h) of a line at signed
// distance h from its centre, (pi - acos(h) + h sqrt(1 - h²)) / pi, 0 below -1 and 1 above 1.
fn disc_part_below(h: f32) -> f32 {
    let x = clamp(h, -1.0, 1.0);
    return (PI - acos(x) + x * sqrt(1.0 - x * x)) / PI;
}

// The part of a lens disc of radius c lying between two parallel lines at signed distances
// low < high from its centre (the same in any unit as c).
fn disc_part_between(low: f32, high: f32, c: f32) -> f32 {
    return disc_part_below(high / c) - disc_part_below(low / c);
}
