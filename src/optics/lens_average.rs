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
//! substitution that smooths the square-root ends; [`MeanNormalTable`] samples `Z / A` on a
//! grid whose lines fall where the region changes shape, and shaders/lens_average.wgsl
//! interpolates it as [`MeanNormalTable::lookup`] does.

use super::coverage::disc_overlap_parts;

/// Samples along each axis of the table.
pub const MEAN_NORMAL_TABLE_SIZE: usize = 129;

/// The footprint radius `v` of table row `t` (0..=1): rows follow `t = sqrt(v) / 2` up to
/// `v = 1` (the mean normal moves like `sqrt(v)` for tiny footprints) and `t = 1 - 1 / (2 v)`
/// beyond (to `t = 1` for a footprint larger than any atom, a half-plane at the atom);
/// `atom_row` is the inverse.
fn v_of_row(t: f64) -> f64 {
    if t <= 0.5 { (2.0 * t).powi(2) } else { 0.5 / (1.0 - t).max(1.0e-9) }
}

/// The lateral distance `u` of table column `w` (0..=1) for a footprint `v`: the table covers
/// `|1 - v| <= u <= 1 + v`, where the footprint and the atom's disc overlap without one
/// holding the other (nearer the centre a lit shell needs no table: for `v >= 1` the footprint
/// holds the whole atom and the mean is `(0, 2/3)`, for `v < 1` it is the opaque core's part).
/// Columns refine towards the rim (`w = 1 - sqrt(1 - s)` for the fraction `s` of the range),
/// where the region shrinks to a sliver and the normal tilts like a square root.
fn u_of_column(w: f64, v: f64) -> f64 {
    let inner = (1.0 - v).abs();
    inner + ((1.0 + v) - inner) * (1.0 - (1.0 - w).powi(2))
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

/// The mean normal's component towards the viewer sampled on the table's grid, row-major
/// (rows: footprint radius; columns: lateral distance), as signed 16-bit fractions as the GPU
/// stores them. Its component along the offset needs no table: it is `u S / A` in closed form
/// (`coverage::disc_overlap_parts`), from what the shell's opacity computes anyway.
pub struct MeanNormalTable {
    /// The table's entries, row by row, times 32767.
    pub values: Vec<i16>,
}

/// A component in [-1, 1] as WGSL's `pack2x16snorm` stores it.
fn snorm16(x: f64) -> i16 {
    (x.clamp(-1.0, 1.0) * 32767.0).round() as i16
}

/// What WGSL's `unpack2x16snorm` reads back.
fn from_snorm16(x: i16) -> f32 {
    (x as f32 / 32767.0).max(-1.0)
}

impl MeanNormalTable {
    /// Computes the table (once, at start-up).
    pub fn build() -> Self {
        let n = MEAN_NORMAL_TABLE_SIZE;
        let step = 1.0 / (n - 1) as f64;
        let values = (0..n * n)
            .map(|k| {
                let v = if k / n == n - 1 { 1.0e6 } else { v_of_row((k / n) as f64 * step) };
                snorm16(mean_normal(u_of_column((k % n) as f64 * step, v), v)[1])
            })
            .collect();
        Self { values }
    }

    /// The mean normal at `(u, v)` for `u >= |1 - v|` (nearer, the table's first column), in
    /// the f32 arithmetic of the shaders: along the offset in closed form (shaders/coverage.wgsl),
    /// towards the viewer by bilinear interpolation (shaders/lens_average.wgsl).
    pub fn lookup(&self, u: f32, v: f32) -> [f32; 2] {
        let [area, segment] = disc_overlap_parts(u, 1.0, v);
        [u * segment / area.max(1.0e-30), self.towards(u, v)]
    }

    fn towards(&self, u: f32, v: f32) -> f32 {
        let n = MEAN_NORMAL_TABLE_SIZE;
        let scale = (n - 1) as f32;
        let [t0, ft, inner, per_span] = atom_row(v);
        let w = (1.0 - (1.0 - ((u - inner) * per_span).clamp(0.0, 1.0)).sqrt()) * scale;
        let w0 = w.floor().min(scale - 1.0);
        let fw = w - w0;
        let at = |row: f32, column: f32| from_snorm16(self.values[row as usize * n + column as usize]);
        let lerp = |a: f32, b: f32, f: f32| a * (1.0 - f) + b * f;
        let low = lerp(at(t0, w0), at(t0, w0 + 1.0), fw);
        let high = lerp(at(t0 + 1.0, w0), at(t0 + 1.0, w0 + 1.0), fw);
        lerp(low, high, ft)
    }

    /// The table as the GPU reads it: for each cell of the grid (row and column but the
    /// last), its four corners packed as `pack2x16snorm` packs them (this row at this column
    /// and the next; the next row at both), so that a bilinear lookup is one 8-byte read.
    pub fn cells(&self) -> Vec<[u32; 2]> {
        let n = MEAN_NORMAL_TABLE_SIZE;
        let pack = |k: usize| self.values[k] as u16 as u32 | (self.values[k + 1] as u16 as u32) << 16;
        (0..(n - 1) * (n - 1))
            .map(|cell| {
                let k = (cell / (n - 1)) * n + cell % (n - 1);
                [pack(k), pack(k + n)]
            })
            .collect()
    }
}

/// What a lit shell's vertex works out once for its atom (`lens_table_row` in
/// shaders/lens_average.wgsl): the table row below `v`, the weight of the row above, where the
/// columns start (`|1 - v|`) and one over how far they reach (to `1 + v`), so that a fragment
/// multiplies rather than divides.
fn atom_row(v: f32) -> [f32; 4] {
    let scale = (MEAN_NORMAL_TABLE_SIZE - 1) as f32;
    let t = if v <= 1.0 { 0.5 * v.max(0.0).sqrt() } else { 1.0 - 0.5 / v } * scale;
    let t0 = t.floor().min(scale - 1.0);
    let inner = (1.0 - v).abs();
    [t0, t - t0, inner, 1.0 / ((1.0 + v) - inner)]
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

    /// The table and the quadrature against brute-force integration over the footprint,
    /// within 1e-3, over a grid of (d/r, c/r) and for light from several directions.
    /// (Nearer the centre the discs nest: `limits` checks the footprint holding the atom.)
    #[test]
    fn table_equals_brute_force_over_the_footprint() {
        let table = MeanNormalTable::build();
        let lights = [[0.0, 1.0], [-0.3, 0.95], [0.6, 0.8], [1.0, 0.0], [-0.8, 0.6]];
        let mut worst = 0.0f64;
        for v in [0.05, 0.1, 0.25, 0.5, 0.8, 1.0, 1.3, 2.0, 4.0, 10.0] {
            // The table's domain, where the discs overlap without nesting.
            let inner = (1.0f64 - v).abs();
            for k in 0..10 {
                let u = inner + ((1.0 + v) - inner) * k as f64 / 10.0;
                let exact = brute_force(u, v);
                let quadrature = mean_normal(u, v);
                let looked_up = table.lookup(u as f32, v as f32);
                for light in lights {
                    let dot = |m: [f64; 2]| m[0] * light[0] + m[1] * light[1];
                    let table_dot = looked_up[0] as f64 * light[0] + looked_up[1] as f64 * light[1];
                    assert!((dot(quadrature) - dot(exact)).abs() < 1e-3, "quadrature at u={u} v={v}");
                    let error = (table_dot - dot(exact)).abs();
                    worst = worst.max(error);
                    assert!(error < 1e-3, "table at u={u} v={v}: {looked_up:?} vs {exact:?}");
                }
            }
        }
        eprintln!("worst table error {worst:.2e}");
    }
}
