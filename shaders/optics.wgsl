// The optics of docs/method.md, as src/optics/ computes them on the CPU (keep the two alike).
#define_import_path molfocus::optics

const PI: f32 = 3.14159265358979;
// Keep in sync with SHARP_COC_RATIO in src/optics/coverage.rs.
const SHARP_COC_RATIO: f32 = 1.0e-3;

// "Thin-lens camera": radius of the circle of confusion in the plane at view depth `depth`,
// c(z) = a |z - z_f| / z_f.
fn coc_radius(depth: f32, focus_distance: f32, aperture_radius: f32) -> f32 {
    return aperture_radius * abs(depth - focus_distance) / focus_distance;
}

// "The shell and its opacity": A(d; r, c), the overlap of the atom's disc (radius r) and the
// lens cone's cross-section (radius c) whose centres are d apart.
fn disc_overlap(d: f32, r: f32, c: f32) -> f32 {
    if d >= r + c {
        return 0.0;
    }
    if d <= abs(r - c) {
        let m = min(r, c);
        return PI * m * m;
    }
    let k = sqrt(max((-d + r + c) * (d + r - c) * (d - r + c) * (d + r + c), 0.0));
    let a_r = r * r * acos(clamp((d * d + r * r - c * c) / (2.0 * d * r), -1.0, 1.0));
    let a_c = c * c * acos(clamp((d * d + c * c - r * r) / (2.0 * d * c), -1.0, 1.0));
    return a_r + a_c - 0.5 * k;
}

// alpha(d) = A(d; r, c) / (pi c^2): the fraction of the lens that sees the atom; the opaque
// sphere as c -> 0.
fn lens_coverage(d: f32, r: f32, c: f32) -> f32 {
    if c <= SHARP_COC_RATIO * r {
        return select(0.0, 1.0, d < r);
    }
    return min(disc_overlap(d, r, c) / (PI * c * c), 1.0);
}
