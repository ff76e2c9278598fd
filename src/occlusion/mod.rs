//! Ambient occlusion in object space, per atom, from the atoms alone (docs/method.md "Ambient
//! occlusion"). For each atom, rays leave its surface along each of [`caps::DIRECTIONS`] normals
//! ω and travel the radius of influence R; a neighbour blocks exactly a cap of those directions
//! (worked out in [`blocked_sines`]), so the atom's radial visibility v(ω) is one mask, the union
//! of its neighbours' caps looked up in a table. v is kept as its first-order spherical
//! harmonics, and the cosine-weighted visibility of the surface point with normal n follows in
//! closed form: AO(n) = v₀ + ⅔ v₁·n (the clamped-cosine kernel's band-1 factor, Ramamoorthi &
//! Hanrahan 2001). Four numbers per atom, linear in n, so the lens-averaged shading of a blurred
//! atom averages it exactly by evaluating it at the mean normal.

pub mod caps;

use crate::spatial::Grid;
use caps::{DIRECTIONS, EMPTY, Mask, cap_entries, cap_table};
use glam::{Vec3, Vec4, Vec4Swizzles};
use std::ops::ControlFlow;
use wide::{CmpEq, CmpGe, CmpGt, CmpLt, f32x8, i32x8};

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

/// An ambient-occlusion setting out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OcclusionSettingsError {
    /// The radius of influence is outside 0..=MAX_RADIUS_ANGSTROM.
    #[error("ambient occlusion radius must be between 0 and {MAX_RADIUS_ANGSTROM} Å, not {0}")]
    Radius(f32),
    /// The strength is outside 0..=1.
    #[error("ambient occlusion strength must be between 0 and 1, not {0}")]
    Strength(f32),
}

impl OcclusionSettings {
    /// Checks the ranges; the error names the setting.
    pub fn validate(&self) -> Result<(), OcclusionSettingsError> {
        if !(0.0..=MAX_RADIUS_ANGSTROM).contains(&self.radius_angstrom) {
            return Err(OcclusionSettingsError::Radius(self.radius_angstrom));
        }
        if !(0.0..=1.0).contains(&self.strength) {
            return Err(OcclusionSettingsError::Strength(self.strength));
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

/// The sine of the angular radius of the cap of directions ω (about u, the unit direction to
/// the centre) in which rays from a point, travelling `reach`, meet eight spheres of radii
/// `r_j` whose centres are `offset` away (d = |offset|).
///
/// The ray is t ω for t in [0, reach]; it meets the sphere where t² − 2 t d cos + d² < r_j²,
/// that is cos(ω, u) > g(t) = (t² + d² − r_j²) / (2 t d), for some t. g is smallest at the
/// tangent t = √(d² − r_j²), where the cap is the tangent cone, sin = r_j / d; when the tangent
/// lies past the ray's end, at t = reach: cos = (reach² + d² − r_j²) / (2 reach d). A sphere
/// holding the point gives a sine above 1, which the table reads as a hemisphere.
#[inline(always)]
pub fn blocked_sines(offset: [f32x8; 3], r_j: f32x8, reach: f32) -> f32x8 {
    let [x, y, z] = offset;
    let d2 = x * x + y * y + z * z;
    let inverse_d = f32x8::ONE / d2.sqrt();
    let tangent = r_j * inverse_d;
    let r2 = r_j * r_j;
    let cos = (d2 - r2 + reach * reach) * inverse_d * (0.5 / reach);
    let clipped = (f32x8::ONE - cos * cos).fast_max(f32x8::ZERO).sqrt();
    d2.cmp_gt(r2 + reach * reach).blend(clipped, tangent)
}

/// Every atom's occlusion by the others within `radius` Å of its surface (`spheres`: centre
/// xyz and radius w, Å). Linear time: neighbours come from a grid; the atoms are split over
/// the machine's threads.
pub fn ambient_occlusion(spheres: &[Vec4], radius: f32) -> Vec<Occlusion> {
    let r_max = spheres.iter().filter(|s| s.is_finite()).map(|s| s.w).fold(0.0f32, f32::max);
    let grid = Grid::new(spheres, (radius + 2.0 * r_max) / 3.0);
    let columns = Columns::from_spheres(&grid.spheres);
    // Atoms are taken in the grid's order, so that neighbours' work reads the same memory.
    let mut sorted = vec![Occlusion::NONE; grid.spheres.len()];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(sorted.len().div_ceil(1024).max(1));
    let chunk = sorted.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (c, part) in sorted.chunks_mut(chunk).enumerate() {
            let (grid, columns) = (&grid, &columns);
            scope.spawn(move || {
                let mut scratch = Scratch::default();
                for (k, o) in part.iter_mut().enumerate() {
                    let atom = Atom { sphere: grid.spheres[c * chunk + k], radius, r_max };
                    *o = atom_occlusion(atom, grid, columns, &mut scratch);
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
/// from each point (real structures have at most 36 in our test files; past it, every
/// neighbour is also seen from the centre, as far ones), and at most this many neighbours per
/// Å³ of the ball the atom's rays reach are taken at all (real ones: at most 0.12, water 0.09;
/// solid matter stays below 0.2).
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
    /// The normals' x, y and z, eight points a lane set, for the burial test.
    normal_lanes: [[f32x8; 3]; CANDIDATE_POINTS / LANES],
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
        let normal_lanes = std::array::from_fn(|b| {
            let lane = |axis: usize| f32x8::new(std::array::from_fn(|l| normals[b * LANES + l][axis]));
            [lane(0), lane(1), lane(2)]
        });
        let mut points = SurfacePoints {
            normals,
            normal_lanes,
            hemispheres,
            hemisphere_weights: [0.0; CANDIDATE_POINTS],
            byte_sums,
        };
        points.hemisphere_weights =
            std::array::from_fn(|s| points.normals[s].dot(points.direction_sum(points.hemispheres[s])));
        points
    })
}

/// Spheres as four columns (centre x, y, z and radius), padded to a whole number of vector
/// lanes, so that their caps are worked out eight at a time ([`caps_union`]).
#[derive(Default)]
struct Columns {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    w: Vec<f32>,
    len: usize,
}

impl Columns {
    fn clear(&mut self) {
        self.len = 0;
    }

    /// Room for `more` spheres past the end, and the lanes of the last batch.
    fn reserve(&mut self, more: usize) {
        let size = (self.len + more).next_multiple_of(LANES);
        if self.x.len() < size {
            for column in [&mut self.x, &mut self.y, &mut self.z, &mut self.w] {
                column.resize(size, 0.0);
            }
        }
    }

    /// Appends `sphere`. Needs the room of [`Self::reserve`].
    #[inline(always)]
    fn push(&mut self, sphere: Vec4) {
        let k = self.len;
        (self.x[k], self.y[k], self.z[k], self.w[k]) = (sphere.x, sphere.y, sphere.z, sphere.w);
        self.len += 1;
    }

    /// The eight spheres from `start` on, as lanes (past the end, the padding).
    #[inline(always)]
    fn lanes_at(&self, start: usize) -> [f32x8; 4] {
        let lane = |column: &[f32]| f32x8::new(column[start..start + LANES].try_into().expect("eight lanes"));
        [lane(&self.x), lane(&self.y), lane(&self.z), lane(&self.w)]
    }

    /// Appends the spheres of `slots` of `columns` that `keep` accepts (given, a lane each,
    /// the squared distance of the centre from `centre` and the radius), in order, until it
    /// holds `most` (a run of a heap can hold thousands, so the count is checked a batch at a
    /// time). Whether it is full. The lanes are tested together and only the kept ones (about
    /// a third) copied, walking the mask's set bits: 1.1x faster than copying every lane and
    /// counting only the kept.
    #[inline(always)]
    fn gather(
        &mut self,
        columns: &Columns,
        slots: std::ops::Range<usize>,
        centre: Vec3,
        most: usize,
        keep: impl Fn(f32x8, f32x8) -> f32x8,
    ) -> bool {
        self.reserve(slots.len());
        for start in slots.clone().step_by(LANES) {
            if self.len >= most {
                break;
            }
            let [x, y, z, w] = columns.lanes_at(start);
            let (dx, dy, dz) = (x - centre.x, y - centre.y, z - centre.z);
            let mut bits = (first_lanes(slots.end - start) & keep(dx * dx + dy * dy + dz * dz, w)).move_mask();
            let [x, y, z, w] = [x, y, z, w].map(f32x8::to_array);
            while bits != 0 {
                let l = bits.trailing_zeros() as usize;
                self.push(Vec4::new(x[l], y[l], z[l], w[l]));
                bits &= bits - 1;
            }
        }
        let full = self.len >= most;
        self.len = self.len.min(most);
        full
    }

    fn from_spheres(spheres: &[Vec4]) -> Self {
        let mut columns = Self::default();
        columns.reserve(spheres.len() + LANES);
        for &s in spheres {
            columns.push(s);
        }
        columns
    }
}

/// Lanes of [`f32x8`].
const LANES: usize = 8;

/// The lane mask of the first `count` lanes (all of them from eight on).
#[inline(always)]
fn first_lanes(count: usize) -> f32x8 {
    f32x8::from_i32x8(i32x8::new([0, 1, 2, 3, 4, 5, 6, 7])).cmp_lt(f32x8::splat(count as f32))
}

/// The lane mask that keeps every lane.
#[inline(always)]
fn every_lane() -> f32x8 {
    f32x8::ZERO.cmp_eq(f32x8::ZERO)
}

/// The union of the caps that the spheres of `spheres` block for rays that leave `origin` and
/// travel `reach` ([`blocked_sines`]), of the spheres that `keep` (given the offsets to the
/// centres and the radii, a lane mask) accepts.
#[inline(always)]
fn caps_union(spheres: &Columns, origin: Vec3, reach: f32, keep: impl Fn([f32x8; 3], f32x8) -> f32x8) -> Mask {
    let table = cap_table();
    let mut union = 0;
    for b in 0..spheres.len.div_ceil(LANES) {
        let [x, y, z, w] = spheres.lanes_at(b * LANES);
        let offset = [x - origin.x, y - origin.y, z - origin.z];
        let entries = cap_entries(offset, blocked_sines(offset, w, reach));
        let kept = (first_lanes(spheres.len - b * LANES) & keep(offset, w)).blend(entries, f32x8::splat(EMPTY as f32));
        for index in kept.fast_trunc_int().to_array() {
            union |= table.mask(index as u32);
        }
    }
    union
}

/// An atom whose occlusion is worked out: its sphere, and the settings the whole molecule shares.
#[derive(Clone, Copy)]
struct Atom {
    sphere: Vec4,
    radius: f32,
    r_max: f32,
}

/// What one thread reuses from atom to atom.
#[derive(Default)]
struct Scratch {
    near: Columns,
    far: Columns,
    /// The near neighbours that overlap the atom (only they can bury a point of its surface),
    /// each as the offset o of its centre and the τ for which the surface point of normal n lies
    /// inside it when n · o >= τ: |r n - o|² <= r_j² is n · o >= (r² + |o|² - r_j²) / 2r.
    overlapping: Vec<Vec4>,
    exposed: Vec<usize>,
}

fn atom_occlusion(atom: Atom, grid: &Grid, columns: &Columns, scratch: &mut Scratch) -> Occlusion {
    let points = surface_points();
    let (centre, r, radius) = (atom.sphere.truncate(), atom.sphere.w, atom.radius);
    // Neighbours close to the surface shadow its points differently (each point sees them from
    // its own place); farther ones are seen alike from every point, as from the centre.
    let Scratch { near, far, overlapping, exposed } = scratch;
    near.clear();
    overlapping.clear();
    // The near ones' centres lie within this of the atom's: within the gap of its surface and
    // within reach of its rays.
    let limit = |w: f32x8| w + (r + NEAR_GAP_ANGSTROM.min(radius));
    let apart = f32x8::splat(1.0e-8);
    grid.near(centre, r + atom.r_max + NEAR_GAP_ANGSTROM.min(radius), |run, first| {
        // The atom itself, or a coincident one (a duplicated record), casts no shadow.
        let full = near.gather(columns, first..first + run.len(), centre, MAX_NEAR, |d2, w| {
            d2.cmp_lt(limit(w) * limit(w)) & d2.cmp_ge(apart)
        });
        if full { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    });
    for k in 0..near.len {
        let (offset, r_j) = (Vec3::new(near.x[k], near.y[k], near.z[k]) - centre, near.w[k]);
        let d2 = offset.length_squared();
        if d2 < (r + r_j) * (r + r_j) {
            overlapping.push(offset.extend((r * r + d2 - r_j * r_j) / (2.0 * r)));
        }
    }
    // The candidate points no neighbour buries (only one that overlaps the atom can), and of
    // them at most SURFACE_POINTS, evenly through the lattice's order (which spirals over the
    // sphere), so that they spread over the exposed part. An atom with none is never seen.
    exposed.clear();
    for (b, [x, y, z]) in points.normal_lanes.iter().enumerate() {
        let buried = overlapping
            .iter()
            .fold(f32x8::ZERO, |buried, o| buried | (*x * o.x + *y * o.y + *z * o.z).cmp_ge(f32x8::splat(o.w)));
        let mut free = !buried.move_mask() & 0xff;
        while free != 0 {
            exposed.push(b * LANES + free.trailing_zeros() as usize);
            free &= free - 1;
        }
    }
    let count = exposed.len().min(SURFACE_POINTS);
    if count == 0 {
        return Occlusion::NONE;
    }
    let pick = |k: usize| exposed[if count > 1 { k * (exposed.len() - 1) / (count - 1) } else { 0 }];
    // The far neighbours, seen from the centre; with a heap past MAX_NEAR, every neighbour is.
    let all_far = near.len == MAX_NEAR;
    let ball = r + radius + atom.r_max;
    let budget = (MAX_DENSITY * 4.0 / 3.0 * std::f32::consts::PI * ball * ball * ball) as usize + 64;
    far.clear();
    grid.near(centre, ball, |run, first| {
        let full = far.gather(columns, first..first + run.len(), centre, budget, |d2, w| {
            let reach = w + (r + radius);
            let far_enough = if all_far { every_lane() } else { d2.cmp_ge(limit(w) * limit(w)) };
            d2.cmp_lt(reach * reach) & d2.cmp_ge(apart) & far_enough
        });
        if full { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    });
    let far = caps_union(far, centre, r + radius, |_, _| every_lane());
    // The cosine-weighted visible fraction at each point (the near neighbours seen from it),
    // then AO(n) = a + b·n fitted to them by least squares (normal equations, 4 × 4).
    let mut normal_matrix = glam::Mat4::ZERO;
    let mut rhs = Vec4::ZERO;
    for s in (0..count).map(pick) {
        let n = points.normals[s];
        let p = centre + n * r;
        // A neighbour wholly below the point's horizon blocks only directions not counted.
        let above = |[x, y, z]: [f32x8; 3], w: f32x8| (x * n.x + y * n.y + z * n.z).cmp_gt(-w);
        let blocked = far | caps_union(near, p, radius, above) | !points.hemispheres[s];
        let seen = n.dot(points.direction_sum(!blocked));
        let x = Vec4::new(1.0, n.x, n.y, n.z);
        normal_matrix += glam::Mat4::from_cols(x * x.x, x * x.y, x * x.z, x * x.w);
        rhs += x * (seen / points.hemisphere_weights[s]).clamp(0.0, 1.0);
    }
    // A little ridge on the slope keeps the fit defined when only a few points are exposed.
    normal_matrix += glam::Mat4::from_diagonal(Vec4::new(0.0, 0.1, 0.1, 0.1));
    let fit = normal_matrix.inverse() * rhs;
    Occlusion { constant: fit.x, linear: fit.yzw() }
}

#[cfg(test)]
mod tests;
