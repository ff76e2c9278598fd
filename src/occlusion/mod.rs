//! Ambient occlusion in object space, per atom, from the atoms alone (docs/method.md "Ambient
//! occlusion"). For each atom, rays leave its surface along each of [`caps::DIRECTIONS`] normals
//! ω and travel the radius of influence R; a neighbour blocks exactly a cap of those directions
//! (worked out in [`blocked_cap`]), so the atom's radial visibility v(ω) is one mask, the union
//! of its neighbours' caps looked up in a table. v is kept as its first-order spherical
//! harmonics, and the cosine-weighted visibility of the surface point with normal n follows in
//! closed form: AO(n) = v₀ + ⅔ v₁·n (the clamped-cosine kernel's band-1 factor, Ramamoorthi &
//! Hanrahan 2001). Four numbers per atom, linear in n, so the lens-averaged shading of a blurred
//! atom averages it exactly by evaluating it at the mean normal.

pub mod caps;

use crate::spatial::Grid;
use caps::{DIRECTIONS, Mask, cap_table};
use glam::{Vec3, Vec4, Vec4Swizzles};
use std::ops::ControlFlow;

/// An atom's ambient occlusion: the visible fraction of the sky at its surface point of unit
/// normal n (world space) is `constant + linear · n`, clamped to [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Occlusion {
    /// `a`: the occlusion averaged over the atom.
    pub constant: f32,
    /// `b`: how it changes with the surface normal.
    pub linear: Vec3,
}

impl Occlusion {
    /// No occlusion.
    pub const NONE: Self = Self { constant: 1.0, linear: Vec3::ZERO };

    /// The ambient light reaching the surface with this normal, `a + b . n`, clamped to 0..1.
    pub fn at(self, normal: Vec3) -> f32 {
        (self.constant + self.linear.dot(normal)).clamp(0.0, 1.0)
    }

    /// Weakened towards no occlusion: strength 1 keeps it, 0 removes it (linear, so still
    /// exactly averaged at a mean normal).
    pub fn with_strength(self, strength: f32) -> Self {
        let s = strength.clamp(0.0, 1.0);
        Self { constant: 1.0 - s * (1.0 - self.constant), linear: s * self.linear }
    }

    /// Four signed bytes, `unpack4x8snorm` order (constant in the lowest), as
    /// `atom_occlusion` in shaders/atoms.wgsl reads them.
    pub fn pack_snorm8(self) -> u32 {
        let byte = |x: f32| ((x.clamp(-1.0, 1.0) * 127.0).round() as i8) as u8;
        u32::from_le_bytes([byte(self.constant), byte(self.linear.x), byte(self.linear.y), byte(self.linear.z)])
    }
}

/// The parameters a user sets.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OcclusionSettings {
    /// Whether atoms are occluded at all.
    pub enabled: bool,
    /// How far from an atom's surface other atoms shadow it, Å.
    pub radius_angstrom: f32,
    /// 0 (none) to 1 (full).
    pub strength: f32,
}

impl Default for OcclusionSettings {
    fn default() -> Self {
        Self { enabled: false, radius_angstrom: DEFAULT_RADIUS_ANGSTROM, strength: 1.0 }
    }
}

/// The default radius of influence, Å.
pub const DEFAULT_RADIUS_ANGSTROM: f32 = 5.0;
/// The radius of influence accepted, Å: beyond it every atom of a protein shadows every other
/// and the cost grows with its cube.
pub const MAX_RADIUS_ANGSTROM: f32 = 20.0;

impl OcclusionSettings {
    /// Checks the ranges; the error names the setting.
    pub fn validate(&self) -> Result<(), String> {
        if !(0.0..=MAX_RADIUS_ANGSTROM).contains(&self.radius_angstrom) {
            return Err(format!(
                "ambient occlusion radius must be between 0 and {MAX_RADIUS_ANGSTROM} Å, not {}",
                self.radius_angstrom
            ));
        }
        if !(0.0..=1.0).contains(&self.strength) {
            return Err(format!("ambient occlusion strength must be between 0 and 1, not {}", self.strength));
        }
        Ok(())
    }

    /// Whether these settings occlude anything at all.
    pub fn active(&self) -> bool {
        self.enabled && self.strength > 0.0 && self.radius_angstrom > 0.0
    }

    /// Each atom's occlusion as the GPU takes it (`pack_snorm8`), in atom order.
    pub fn packed(&self, spheres: &[Vec4]) -> Vec<u32> {
        if !self.active() {
            return vec![Occlusion::NONE.pack_snorm8(); spheres.len()];
        }
        ambient_occlusion(spheres, self.radius_angstrom)
            .iter()
            .map(|o| o.with_strength(self.strength).pack_snorm8())
            .collect()
    }
}

/// The directions ω (as cos(ω, u) > the returned value, u the unit direction from `centre_distance`
/// away) in which a ray from the surface of an atom of radius `r`, leaving along its normal ω
/// and travelling `reach`, meets a neighbour of radius `r_j` whose centre is `d` away.
///
/// The ray is t ω for t in [r, r + reach]; it meets the neighbour where
/// t² − 2 t d cos + d² < r_j², that is cos > g(t) = (t² + d² − r_j²) / (2 t d), for some t.
/// g is smallest at t = √(d² − r_j²) (the tangent: the cap seen from the centre), so the
/// blocked set is the cap cos > g(clamp(√(d² − r_j²), r, r + reach)).
pub fn blocked_cap(r: f32, reach: f32, r_j: f32, d: f32) -> f32 {
    let t = (d * d - r_j * r_j).max(0.0).sqrt().clamp(r, r + reach);
    (t * t + d * d - r_j * r_j) / (2.0 * t * d)
}

/// Every atom's occlusion by the others within `radius` Å of its surface (`spheres`: centre
/// xyz and radius w, Å). Linear time: neighbours come from a grid; the atoms are split over
/// the machine's threads.
pub fn ambient_occlusion(spheres: &[Vec4], radius: f32) -> Vec<Occlusion> {
    let r_max = spheres.iter().filter(|s| s.is_finite()).map(|s| s.w).fold(0.0f32, f32::max);
    let grid = Grid::new(spheres, (radius + 2.0 * r_max) * 0.25);
    // Atoms are taken in the grid's order, so that neighbours' work reads the same memory.
    let mut sorted = vec![Occlusion::NONE; grid.spheres.len()];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(sorted.len().div_ceil(1024).max(1));
    let chunk = sorted.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (c, part) in sorted.chunks_mut(chunk).enumerate() {
            let grid = &grid;
            scope.spawn(move || {
                let mut scratch = Scratch::default();
                for (k, o) in part.iter_mut().enumerate() {
                    *o = atom_occlusion(grid.spheres[c * chunk + k], grid, radius, r_max, &mut scratch);
                }
            });
        }
    });
    let mut out = vec![Occlusion::NONE; spheres.len()];
    for (o, &i) in sorted.into_iter().zip(&grid.indices) {
        out[i as usize] = o;
    }
    out
}

/// Neighbours whose surface is within this of the atom's are treated as near (seen from each
/// surface point), Å.
const NEAR_GAP_ANGSTROM: f32 = 0.5;

/// Bounds on an atom's work, so that a broken or hostile file (thousands of atoms heaped in a
/// few Å) costs linear time rather than hanging: at most this many near neighbours are seen
/// from each point (the rest from the centre, as far ones; real structures have at most 36 in
/// our test files), and at most this many neighbours per Å³ of the ball the atom's rays reach
/// are taken at all (real ones: at most 0.12, water 0.09; solid matter stays below 0.2).
const MAX_NEAR: usize = 128;
const MAX_DENSITY: f32 = 0.5;

/// Candidate surface points per atom (normals on a Fibonacci lattice): the occlusion is measured
/// at those that no neighbour buries, at most [`SURFACE_POINTS`] of them spread over the exposed
/// part, so that a mostly buried atom is measured over what can be seen of it rather than at
/// the two or three points of a coarse lattice that happen to be free.
pub const CANDIDATE_POINTS: usize = 96;
/// Surface points per atom at which occlusion is measured before the linear fit, at most.
pub const SURFACE_POINTS: usize = 16;

/// Per candidate surface point s: its normal n_s, the directions of its hemisphere
/// (ω_k · n_s > 0) and their cosine weights' sum; and for a set of directions, the sum of its
/// vectors. The cosine-weighted count of a set F of a point's hemisphere is
/// Σ_{k ∈ F} ω_k · n_s = n_s · Σ_{k ∈ F} ω_k, so the vector sum, read a byte of the mask at a
/// time, gives it in 16 reads whatever the set.
struct SurfacePoints {
    normals: [Vec3; CANDIDATE_POINTS],
    hemispheres: [Mask; CANDIDATE_POINTS],
    hemisphere_weights: [f32; CANDIDATE_POINTS],
    /// For byte b of a mask and each value of it, the sum of the directions whose bits it sets.
    byte_sums: Vec<[Vec3; 256]>,
}

impl SurfacePoints {
    fn direction_sum(&self, mask: Mask) -> Vec3 {
        self.byte_sums.iter().enumerate().map(|(b, sums)| sums[(mask >> (8 * b)) as usize & 0xff]).sum()
    }
}

fn surface_points() -> &'static SurfacePoints {
    static POINTS: std::sync::OnceLock<SurfacePoints> = std::sync::OnceLock::new();
    POINTS.get_or_init(|| {
        let directions = &cap_table().directions;
        let normals = std::array::from_fn(|s| caps::fibonacci(s, CANDIDATE_POINTS));
        let hemispheres = std::array::from_fn(|s| {
            (0..DIRECTIONS).filter(|&k| directions[k].dot(normals[s]) > 0.0).fold(0, |m, k| m | 1 << k)
        });
        let byte_sums = (0..DIRECTIONS / 8)
            .map(|b| {
                std::array::from_fn(|value| (0..8).filter(|i| value & 1 << i != 0).map(|i| directions[8 * b + i]).sum())
            })
            .collect();
        let mut points = SurfacePoints { normals, hemispheres, hemisphere_weights: [0.0; CANDIDATE_POINTS], byte_sums };
        points.hemisphere_weights =
            std::array::from_fn(|s| points.normals[s].dot(points.direction_sum(points.hemispheres[s])));
        points
    })
}

/// What one thread reuses from atom to atom.
#[derive(Default)]
struct Scratch {
    near: Vec<Vec4>,
    /// The near neighbours that overlap the atom (only they can bury a point of its surface),
    /// each as the offset o of its centre and the τ for which the surface point of normal n lies
    /// inside it when n · o >= τ: |r n - o|² <= r_j² is n · o >= (r² + |o|² - r_j²) / 2r.
    overlapping: Vec<Vec4>,
    exposed: Vec<usize>,
}

fn atom_occlusion(sphere: Vec4, grid: &Grid, radius: f32, r_max: f32, scratch: &mut Scratch) -> Occlusion {
    let table = cap_table();
    let points = surface_points();
    let (centre, r) = (sphere.truncate(), sphere.w);
    // Neighbours close to the surface shadow its points differently (each point sees them from
    // its own place); farther ones are seen alike from every point, as from the centre.
    let (near, overlapping) = (&mut scratch.near, &mut scratch.overlapping);
    near.clear();
    overlapping.clear();
    let mut far: Mask = 0;
    let ball = r + radius + r_max;
    let mut budget = (MAX_DENSITY * 4.0 / 3.0 * std::f32::consts::PI * ball * ball * ball) as usize + 64;
    grid.near(centre, ball, |run, _| {
        for &other in run {
            let offset = other.truncate() - centre;
            let d2 = offset.length_squared();
            let reach = r + radius + other.w;
            // The atom itself, or a coincident one (a duplicated record), casts no shadow.
            if d2 >= reach * reach || d2 < 1.0e-8 {
                continue;
            }
            if budget == 0 {
                return ControlFlow::Break(());
            }
            budget -= 1;
            let close = r + other.w + NEAR_GAP_ANGSTROM;
            if d2 < close * close && near.len() < MAX_NEAR {
                near.push(other);
                if d2 < (r + other.w) * (r + other.w) {
                    overlapping.push(offset.extend((r * r + d2 - other.w * other.w) / (2.0 * r)));
                }
            } else {
                let d = d2.sqrt();
                far |= table.cap(offset, blocked_cap(0.0, r + radius, other.w, d));
            }
        }
        ControlFlow::Continue(())
    });
    // The candidate points no neighbour buries (only one that overlaps the atom can), and of
    // them at most SURFACE_POINTS, evenly through the lattice's order (which spirals over the
    // sphere), so that they spread over the exposed part.
    let exposed = &mut scratch.exposed;
    exposed.clear();
    exposed.extend(
        (0..CANDIDATE_POINTS).filter(|&s| !overlapping.iter().any(|o| points.normals[s].dot(o.truncate()) >= o.w)),
    );
    let count = exposed.len().min(SURFACE_POINTS);
    let pick = |k: usize| exposed[if count > 1 { k * (exposed.len() - 1) / (count - 1) } else { 0 }];
    // The cosine-weighted visible fraction at each of them, then AO(n) = a + b·n fitted to
    // them by least squares (normal equations, 4 × 4).
    let mut normal_matrix = glam::Mat4::ZERO;
    let mut rhs = Vec4::ZERO;
    for s in (0..count).map(pick) {
        let n = points.normals[s];
        let p = centre + n * r;
        let mut blocked: Mask = far | !points.hemispheres[s];
        for other in near.iter() {
            let offset = other.truncate() - p;
            // Wholly below the point's horizon: its cap lies in directions not counted.
            if offset.dot(n) <= -other.w {
                continue;
            }
            let d = offset.length();
            blocked |= table.cap(offset, blocked_cap(0.0, radius, other.w, d));
        }
        let seen = n.dot(points.direction_sum(!blocked));
        let x = Vec4::new(1.0, n.x, n.y, n.z);
        normal_matrix += glam::Mat4::from_cols(x * x.x, x * x.y, x * x.z, x * x.w);
        rhs += x * (seen / points.hemisphere_weights[s]).clamp(0.0, 1.0);
    }
    if normal_matrix.x_axis.x == 0.0 {
        return Occlusion::NONE;
    }
    // A little ridge on the slope keeps the fit defined when only a few points are exposed.
    normal_matrix += glam::Mat4::from_diagonal(Vec4::new(0.0, 0.1, 0.1, 0.1));
    let fit = normal_matrix.inverse() * rhs;
    Occlusion { constant: fit.x, linear: fit.yzw() }
}

#[cfg(test)]
mod tests;
