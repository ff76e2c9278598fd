// The lens-averaged normal of docs/method.md "Lit shells": the mean surface normal of the part
// of an atom that a pixel's lens footprint sees. Its component towards the viewer is fitted,
// for each of a fine grid of footprint radii, as a short series in the lateral distance by
// src/optics/lens_average.rs (`MeanNormalFit`) and evaluated here as `MeanNormalFit::lookup`
// does: the two rows around the atom's footprint radius blended once per vertex, the series
// summed per fragment, so that a fragment reads no memory.
#define_import_path molfocus::lens_average

const ROWS: u32 = #{MEAN_NORMAL_ROWS}u;

// Per row (`GpuMeanNormalRow`), the series' twelve coefficients as three vec4: those of P
// from the constant up, then those of Q.
@group(2) @binding(1) var<storage, read> mean_normal_rows: array<vec4<f32>>;

// What a lit shell's fragments need of its atom's footprint radius v (over the atom radius).
struct LensFit {
    // The series at v: P's coefficients in p and pq.xy, Q's in pq.zw and q.
    p: vec4<f32>,
    pq: vec4<f32>,
    q: vec4<f32>,
    // Where the lateral distances of the series start (|1 - v|), and one over how far they
    // reach (to 1 + v), so that a fragment multiplies rather than divides.
    range: vec2<f32>,
}

// `atom_row` in lens_average.rs, and the blend of its two rows.
fn lens_fit(v: f32) -> LensFit {
    let scale = f32(ROWS - 1u);
    var t: f32;
    if v <= 1.0 {
        t = 0.5 * sqrt(max(v, 0.0)) * scale;
    } else {
        t = (1.0 - 0.5 / v) * scale;
    }
    let row = min(floor(t), scale - 1.0);
    let weight = t - row;
    let low = u32(row) * 3u;
    let high = low + 3u;
    let inner = abs(1.0 - v);
    return LensFit(
        mix(mean_normal_rows[low], mean_normal_rows[high], weight),
        mix(mean_normal_rows[low + 1u], mean_normal_rows[high + 1u], weight),
        mix(mean_normal_rows[low + 2u], mean_normal_rows[high + 2u], weight),
        vec2<f32>(inner, 1.0 / ((1.0 + v) - inner)),
    );
}

// The mean normal's component towards the viewer at lateral distance u (over the atom
// radius): `towards_series` in lens_average.rs, P(y) + sqrt(1 - y^2) Q(y) by Horner's rule.
fn lens_mean_towards(u: f32, fit: LensFit) -> f32 {
    let y = 2.0 * clamp((u - fit.range.x) * fit.range.y, 0.0, 1.0) - 1.0;
    let p = fit.p.x + y * (fit.p.y + y * (fit.p.z + y * (fit.p.w + y * (fit.pq.x + y * fit.pq.y))));
    let q = fit.pq.z + y * (fit.pq.w + y * (fit.q.x + y * (fit.q.y + y * (fit.q.z + y * fit.q.w))));
    return p + sqrt(max(1.0 - y * y, 0.0)) * q;
}
