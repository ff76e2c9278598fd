//! Lens-averaged shading in O(1): the mean surface normal of the part of an atom that a
//! pixel's lens footprint sees, tabulated once over the two numbers it depends on
//! (docs/method.md, "Lit shells").
//!
//! A shell fragment's colour is the average, over the lens samples that see the atom, of the
//! shading at the sphere point each sample's ray meets. In the plane through the atom centre
//! across the pixel ray, the samples fill the footprint disc (radius `c`, centred at lateral
//! distance `d` from the atom centre); those that see the atom fill its intersection `R` with
//! the atom's disc (radius `r`). In units of `r` (`u = d/r`, `v = c/r`), the point `(x, y)` of
//! `R` sees the normal `(x, y, sqrt(1 - x^2 - y^2))`, so the mean normal is
//!
//! `n(u, v) = (X / A) e + (Z / A) (-dir)`, with `A = |R|`, `X = ∫_R x`, `Z = ∫_R sqrt(1 - x^2 - y^2)`,
//!
//! `e` the unit offset from the atom centre towards the footprint's centre (by symmetry the
//! mean has no `y` part). Diffuse light is linear in the normal (until it is clamped at the
//! terminator), so its lens average is `max(L . n, 0)`; the specular lobe is filtered by the
//! spread of the normals that `|n| < 1` measures (Toksvig 2005), in shaders/shading.wgsl.
//!
//! `X = u S` in closed form (`S` the footprint disc's segment of the overlap,
//! [`super::coverage::disc_overlap_parts`]). The integrals are computed in strips across `x`,
//! each strip's `y` integral in closed form, by Gauss-Legendre quadrature in a cosine
//! substitution that smooths the square-root ends. [`MeanNormalFit`] holds `Z / A`, for each
//! of a fine grid of footprint radii, as a short series in the lateral distance fitted by
//! least squares; shaders/lens_average.wgsl interpolates the series between rows per vertex
//! and sums it per fragment, as [`MeanNormalFit::lookup`] does: no memory read a fragment.

use super::coverage::disc_overlap_parts;

/// Rows of the fit: footprint radii on the grid of `v_of_row`.
pub const MEAN_NORMAL_ROWS: usize = 513;
/// Coefficients per row: `P` and `Q`, each of degree [`SERIES_DEGREE`] (`towards_series`).
pub const MEAN_NORMAL_TERMS: usize = 2 * (SERIES_DEGREE + 1);
const SERIES_DEGREE: usize = 5;
/// Points of each row's least-squares fit, even in the angle `theta` of `towards_series`.
const FIT_POINTS: usize = 40;
/// The weight of the range's two ends in the fit.
const END_WEIGHT: f64 = 30.0;

/// The footprint radius `v` of row `t` (0..=1): rows follow `t = sqrt(v) / 2` up to `v = 1`
/// (the mean normal moves like `sqrt(v)` for tiny footprints) and `t = 1 - 1 / (2 v)` beyond
/// (to `t = 1` for a footprint larger than any atom, a half-plane at the atom); `atom_row` is
/// the inverse.
fn v_of_row(t: f64) -> f64 {
    if t <= 0.5 { (2.0 * t).powi(2) } else { 0.5 / (1.0 - t).max(1.0e-9) }
}

/// `(X / A, Z / A)`: the mean normal's component along the offset and towards the viewer,
/// for the footprint at `u` of radius `v` (atom radius 1), by quadrature (f64).
pub fn mean_normal(u: f64, v: f64) -> [f64; 2] {
    let (u, v) = (u.max(0.0), v.max(0.0));
    if v < 1.0e-9 || u >= 1.0 + v {
        // A point footprint sees one normal; one past the rim sees the rim.
        return if u < 1.0 { [u, (1.0 - u * u).sqrt()] } else { [1.0, 0.0] };
    }
    if u + 1.0 <= v {
        // The footprint holds the whole atom: the mean over the disc is (0, 2/3).
        return [0.0, 2.0 / 3.0];
    }
    let (x0, x1) = ((u - v).max(-1.0), (u + v).min(1.0));
    // Where the two chords are equal: the strip's half-width switches from one disc to the other.
    let cross = if u > 0.0 { (1.0 - v * v + u * u) / (2.0 * u) } else { f64::INFINITY };
    let mut sums = [0.0f64; 3];
    let mut piece = |a: f64, b: f64| {
        for (node, weight) in GAUSS_LEGENDRE_32 {
            // x = a + (b - a)(1 - cos theta) / 2, theta in [0, pi].
            let theta = std::f64::consts::FRAC_PI_2 * (node + 1.0);
            let x = a + (b - a) * (1.0 - theta.cos()) * 0.5;
            let dx = (b - a) * 0.5 * theta.sin() * std::f64::consts::FRAC_PI_2 * weight;
            let a2 = (1.0 - x * x).max(0.0);
            let y = a2.sqrt().min((v * v - (x - u) * (x - u)).max(0.0).sqrt());
            let height =
                if a2 > 0.0 { y * (a2 - y * y).max(0.0).sqrt() + a2 * (y / a2.sqrt()).min(1.0).asin() } else { 0.0 };
            sums[0] += 2.0 * y * dx;
            sums[1] += 2.0 * x * y * dx;
            sums[2] += height * dx;
        }
    };
    if cross > x0 && cross < x1 {
        piece(x0, cross);
        piece(cross, x1);
    } else {
        piece(x0, x1);
    }
    if sums[0] <= 0.0 {
        return [1.0, 0.0];
    }
    [sums[1] / sums[0], sums[2] / sums[0]]
}

/// The series of a row, in the fraction `s = (u - |1 - v|) / ((1 + v) - |1 - v|)` of the
/// range where the footprint and the atom's disc overlap without one holding the other, with
/// `y = 2 s - 1`: `Z / A = P(y) + sqrt(1 - y^2) Q(y)`. With `y = -cos theta` that is a sum of
/// `cos k theta` and `sin k theta`, which follows the square-root change of the region at both
/// ends of the range (the footprint's tangencies to the rim; a polynomial in `u` does not).
/// Nearer the centre the discs nest: for `v >= 1` the footprint holds the whole atom and the
/// mean is `(0, 2/3)`, the series' value at `s = 0`; for `v < 1` that part is the opaque core's.
fn towards_series(coefficients: &[f32; MEAN_NORMAL_TERMS], s: f32) -> f32 {
    let y = 2.0 * s - 1.0;
    let (p, q) = coefficients.split_at(SERIES_DEGREE + 1);
    let horner = |c: &[f32]| c.iter().rev().fold(0.0f32, |sum, &k| sum * y + k);
    horner(p) + (1.0 - y * y).max(0.0).sqrt() * horner(q)
}

/// `Z / A` as one series per row (`towards_series`), rows on the grid of `v_of_row`.
pub struct MeanNormalFit {
    /// Each row's coefficients: `P`'s from the constant up, then `Q`'s.
    pub rows: Vec<[f32; MEAN_NORMAL_TERMS]>,
}

impl MeanNormalFit {
    /// The one fit (built once a process, about 35 ms).
    pub fn get() -> &'static Self {
        static FIT: std::sync::OnceLock<MeanNormalFit> = std::sync::OnceLock::new();
        FIT.get_or_init(Self::build)
    }

    fn build() -> Self {
        let rows = (0..MEAN_NORMAL_ROWS)
            .map(|row| {
                let last = row == MEAN_NORMAL_ROWS - 1;
                let v = if last { 1.0e6 } else { v_of_row(row as f64 / (MEAN_NORMAL_ROWS - 1) as f64) };
                fit_row(v)
            })
            .collect();
        Self { rows }
    }

    /// The mean normal at `(u, v)` for `u >= |1 - v|` (nearer, the series at `s = 0`), in the
    /// f32 arithmetic of the shaders: along the offset in closed form (src/primitive/sphere/sphere_kind.wgsl),
    /// towards the viewer from the two rows around `v` (shaders/lens_average.wgsl).
    pub fn lookup(&self, u: f32, v: f32) -> [f32; 2] {
        let [area, segment] = disc_overlap_parts(u, 1.0, v);
        let (row, weight, inner, per_span) = atom_row(v);
        // WGSL's `mix`.
        let coefficients = std::array::from_fn(|k| self.rows[row][k] * (1.0 - weight) + self.rows[row + 1][k] * weight);
        [u * segment / area.max(1.0e-30), towards_series(&coefficients, ((u - inner) * per_span).clamp(0.0, 1.0))]
    }
}

/// One row's least-squares fit of `Z / A` (f64, by modified Gram-Schmidt on the basis
/// `y^k`, `sqrt(1 - y^2) y^k`), at points even in `theta`, which crowd towards the ends, and at
/// the two ends themselves, weighted so that the series meets them (the rim's 0 exactly).
fn fit_row(v: f64) -> [f32; MEAN_NORMAL_TERMS] {
    let inner = (1.0 - v).abs();
    let points: Vec<(f64, f64, f64)> = (0..=FIT_POINTS + 1)
        .map(|j| {
            let theta = std::f64::consts::PI * (j as f64 - 0.5).clamp(0.0, FIT_POINTS as f64) / FIT_POINTS as f64;
            let y = -theta.cos();
            let u = inner + ((1.0 + v) - inner) * (y + 1.0) * 0.5;
            let weight = if j == 0 || j == FIT_POINTS + 1 { END_WEIGHT } else { 1.0 };
            (y, weight * mean_normal(u, v)[1], weight)
        })
        .collect();
    let basis = |k: usize, y: f64, weight: f64| {
        let power = weight * y.powi((k % (SERIES_DEGREE + 1)) as i32);
        if k <= SERIES_DEGREE { power } else { (1.0 - y * y).max(0.0).sqrt() * power }
    };
    // Columns of the design matrix, orthonormalised in turn (Q); `r[k]` keeps column k of the
    // triangular factor R.
    let mut q: Vec<Vec<f64>> = Vec::with_capacity(MEAN_NORMAL_TERMS);
    let mut r = [[0.0f64; MEAN_NORMAL_TERMS]; MEAN_NORMAL_TERMS];
    for (k, r_k) in r.iter_mut().enumerate() {
        let mut column: Vec<f64> = points.iter().map(|&(y, _, weight)| basis(k, y, weight)).collect();
        for (i, qi) in q.iter().enumerate() {
            r_k[i] = qi.iter().zip(&column).map(|(a, b)| a * b).sum();
            column.iter_mut().zip(qi).for_each(|(c, a)| *c -= r_k[i] * a);
        }
        r_k[k] = column.iter().map(|c| c * c).sum::<f64>().sqrt();
        column.iter_mut().for_each(|c| *c /= r_k[k]);
        q.push(column);
    }
    // R x = Q^T z, by back substitution.
    let mut x: [f64; MEAN_NORMAL_TERMS] = std::array::from_fn(|k| q[k].iter().zip(&points).map(|(a, p)| a * p.1).sum());
    for k in (0..MEAN_NORMAL_TERMS).rev() {
        x[k] = (x[k] - (k + 1..MEAN_NORMAL_TERMS).map(|j| r[j][k] * x[j]).sum::<f64>()) / r[k][k];
    }
    x.map(|c| c as f32)
}

/// What a lit shell's vertex works out once for its atom (`lens_fit` in
/// shaders/lens_average.wgsl): the row below `v`, the weight of the row above, where the
/// range starts (`|1 - v|`) and one over how far it reaches (to `1 + v`), so that a fragment
/// multiplies rather than divides.
fn atom_row(v: f32) -> (usize, f32, f32, f32) {
    let scale = (MEAN_NORMAL_ROWS - 1) as f32;
    let t = if v <= 1.0 { 0.5 * v.max(0.0).sqrt() } else { 1.0 - 0.5 / v } * scale;
    let row = t.floor().min(scale - 1.0);
    let inner = (1.0 - v).abs();
    (row as usize, t - row, inner, 1.0 / ((1.0 + v) - inner))
}

/// Gauss-Legendre nodes and weights on [-1, 1], 32 points.
const GAUSS_LEGENDRE_32: [(f64, f64); 32] = gauss_legendre_32();

/// The 32-point rule by Newton iteration on the Legendre polynomial, at compile time.
const fn gauss_legendre_32() -> [(f64, f64); 32] {
    const N: usize = 32;
    let mut out = [(0.0, 0.0); N];
    let mut i = 0;
    while i < N {
        // Initial guess (Tricomi), then Newton on P_N.
        let mut x = -cos_approx(std::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5));
        let mut derivative = 0.0;
        let mut iteration = 0;
        while iteration < 60 {
            let (mut p0, mut p1) = (1.0, x);
            let mut k = 2;
            while k <= N {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
                k += 1;
            }
            derivative = N as f64 * (x * p1 - p0) / (x * x - 1.0);
            x -= p1 / derivative;
            iteration += 1;
        }
        out[i] = (x, 2.0 / ((1.0 - x * x) * derivative * derivative));
        i += 1;
    }
    out
}

/// cos for the const initial guesses (Taylor series after range reduction to [0, pi]).
const fn cos_approx(x: f64) -> f64 {
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut k = 1;
    while k < 30 {
        term *= -x * x / ((2 * k - 1) as f64 * (2 * k) as f64);
        sum += term;
        k += 1;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mean normal by brute force: the points of a fine grid over the footprint that fall
    /// on the atom (the grid spans the box around both discs' overlap), each seeing the
    /// sphere point in front of it (f64).
    fn brute_force(u: f64, v: f64) -> [f64; 2] {
        const N: i64 = 1200;
        let (x0, x1) = ((u - v).max(-1.0), (u + v).min(1.0));
        let (y0, y1) = (-v.min(1.0), v.min(1.0));
        let (hx, hy) = ((x1 - x0) / N as f64, (y1 - y0) / N as f64);
        let (mut count, mut x_sum, mut z_sum) = (0.0, 0.0, 0.0);
        for i in 0..N {
            let x = x0 + (i as f64 + 0.5) * hx;
            for j in 0..N {
                let y = y0 + (j as f64 + 0.5) * hy;
                let (dx, rho2) = (x - u, x * x + y * y);
                if dx * dx + y * y <= v * v && rho2 < 1.0 {
                    count += 1.0;
                    x_sum += x;
                    z_sum += (1.0 - rho2).sqrt();
                }
            }
        }
        [x_sum / count, z_sum / count]
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let integral = |p: i32| GAUSS_LEGENDRE_32.iter().map(|(x, w)| w * x.powi(p)).sum::<f64>();
        assert!((integral(0) - 2.0).abs() < 1e-13);
        assert!((integral(40) - 2.0 / 41.0).abs() < 1e-13);
        assert!(integral(7).abs() < 1e-14);
    }

    #[test]
    fn limits() {
        assert_eq!(mean_normal(0.3, 0.0), [0.3, (1.0f64 - 0.09).sqrt()]);
        assert_eq!(mean_normal(0.5, 3.0), [0.0, 2.0 / 3.0]);
        let centred = mean_normal(0.0, 0.999_999);
        assert!((centred[0]).abs() < 1e-9 && (centred[1] - 2.0 / 3.0).abs() < 1e-5, "{centred:?}");
        let sliver = mean_normal(1.499, 0.5);
        assert!(sliver[0] > 0.99 && sliver[1] < 0.1, "{sliver:?}");
    }

    /// The fit and the quadrature against brute-force integration over the footprint,
    /// within 1e-3, over a grid of (d/r, c/r) and for light from several directions.
    /// (Nearer the centre the discs nest: `limits` checks the footprint holding the atom.)
    #[test]
    fn fit_equals_brute_force_over_the_footprint() {
        let fit = MeanNormalFit::get();
        let lights = [[0.0, 1.0], [-0.3, 0.95], [0.6, 0.8], [1.0, 0.0], [-0.8, 0.6]];
        let mut worst = 0.0f64;
        for v in [0.05, 0.1, 0.25, 0.5, 0.8, 0.98, 1.0, 1.06, 1.3, 2.0, 4.0, 10.0] {
            // The fit's domain, where the discs overlap without nesting.
            let inner = (1.0f64 - v).abs();
            for k in 0..10 {
                let u = inner + ((1.0 + v) - inner) * k as f64 / 10.0;
                let exact = brute_force(u, v);
                let quadrature = mean_normal(u, v);
                let looked_up = fit.lookup(u as f32, v as f32);
                for light in lights {
                    let dot = |m: [f64; 2]| m[0] * light[0] + m[1] * light[1];
                    let fit_dot = looked_up[0] as f64 * light[0] + looked_up[1] as f64 * light[1];
                    assert!((dot(quadrature) - dot(exact)).abs() < 1e-3, "quadrature at u={u} v={v}");
                    let error = (fit_dot - dot(exact)).abs();
                    worst = worst.max(error);
                    assert!(error < 1e-3, "fit at u={u} v={v}: {looked_up:?} vs {exact:?}");
                }
            }
        }
        eprintln!("worst fit error {worst:.2e}");
    }

    /// The fit against the quadrature between its rows and points, where the region changes
    /// fastest included (footprints near the atom's size): a fine grid of `v` over the rows'
    /// whole range, `u` across the overlap, within 1e-3 (measured: 2.0e-4).
    #[test]
    fn fit_follows_the_quadrature_between_its_rows() {
        let fit = MeanNormalFit::get();
        let mut worst = (0.0f64, 0.0, 0.0);
        for i in 0..1500 {
            let v = 0.01 * (5000.0f64).powf(i as f64 / 1499.0);
            let inner = (1.0 - v).abs();
            for k in 0..=40 {
                // At the inputs as the GPU has them, where a shell is drawn (opacity at least
                // 1/1024, as src/primitive/sphere/sphere_kind.wgsl discards): at the rim the normal tilts like a
                // square root, so a rounding of u there moves it by more than the fit's error.
                let (u, v) = ((inner + ((1.0 + v) - inner) * k as f64 / 40.0) as f32, v as f32);
                if disc_overlap_parts(u, 1.0, v)[0] < std::f32::consts::PI * v * v / 1024.0 {
                    continue;
                }
                let error = (fit.lookup(u, v)[1] as f64 - mean_normal(u as f64, v as f64)[1]).abs();
                if error > worst.0 {
                    worst = (error, u, v);
                }
            }
        }
        eprintln!("worst fit error {:.2e} at u={} v={}", worst.0, worst.1, worst.2);
        assert!(worst.0 < 1e-3, "{worst:?}");
    }
}
