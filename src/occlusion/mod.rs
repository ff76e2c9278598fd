//! Ambient occlusion in object space, per atom, from the atoms alone (docs/method.md "Ambient
//! occlusion"). Each neighbour j of an atom blocks, at the atom's surface point facing it, the
//! cosine-weighted fraction β_j = sin²θ_j of the sky (θ_j its angular radius seen from there,
//! shortened where the rays' reach ends inside it); the blocked fractions add up to an optical
//! depth B(n) = B₀ + B₁·n over the atom's normals (B₀ from Σ β_j, B₁ from Σ β_j u_j, u_j the unit
//! direction to j), and the visible sky is exp(−B(n)) (overlapping occluders combine as
//! independent ones), kept as its first-order spherical harmonics: AO(n) = a + b·n. Four numbers
//! per atom, linear in n, so the lens-averaged shading of a blurred atom averages it exactly by
//! evaluating it at the mean normal. Neighbours in the 27 grid cells about an atom's cell count
//! one by one ([`kernel::near_sums`]); farther ones by their cell's moments, worked out once for
//! every atom of a cell ([`kernel::far_sums`]).

mod cells;
mod kernel;

use crate::spatial::Grid;
use cells::{CellMoments, Columns};
use glam::{Vec3, Vec4};
use kernel::Sums;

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
    /// `view_occlusion` in shaders/primitives.wgsl reads them.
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

/// Every atom's occlusion by the others within `radius` Å of its surface (`spheres`: centre
/// xyz and radius w, Å). Linear time: neighbours come from a grid whose cells hold the whole
/// reach in three cells either way; the cells are split over the machine's threads.
pub fn ambient_occlusion(spheres: &[Vec4], radius: f32) -> Vec<Occlusion> {
    let r_max = spheres.iter().filter(|s| s.is_finite()).map(|s| s.w).fold(0.0f32, f32::max);
    // An atom's rays reach neighbours whose centres are within r + radius + r_max <= 3 cells.
    let grid = Grid::new(spheres, (radius + 2.0 * r_max) / 3.0);
    let columns = Columns::from_spheres(&grid.spheres);
    let moments = CellMoments::new(&grid);
    let far_rows = kernel::FarRows::new(&grid, radius, r_max);
    let mut sorted = vec![Occlusion::NONE; grid.spheres.len()];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(sorted.len().div_ceil(1024).max(1));
    // Whole cells to each thread, about as many atoms each (cells are in slot order).
    let per_thread = sorted.len().div_ceil(threads).max(1);
    let mut parts = Vec::with_capacity(threads);
    let (mut rest, mut first_cell, mut first_slot): (&mut [Occlusion], usize, usize) = (&mut sorted, 0, 0);
    for t in 1..=threads {
        let last = if t == threads { grid.cell_count() } else { grid.cells_before(t * per_thread).max(first_cell) };
        let end_slot = if last == 0 { 0 } else { grid.cell_slots(last - 1).end };
        let (mine, later) = std::mem::take(&mut rest).split_at_mut(end_slot - first_slot);
        parts.push((first_cell..last, mine, first_slot));
        (rest, first_cell, first_slot) = (later, last, end_slot);
    }
    std::thread::scope(|scope| {
        for (cells, out, first) in parts {
            let (grid, columns, moments, far_rows) = (&grid, &columns, &moments, &far_rows);
            scope.spawn(move || {
                for index in cells {
                    let slots = grid.cell_slots(index);
                    if slots.is_empty() {
                        continue;
                    }
                    let cell = grid.cell_at(index);
                    let far = kernel::far_sums(cell, grid, moments, far_rows, radius);
                    for slot in slots {
                        let near = kernel::near_sums(grid.spheres[slot], cell, grid, columns, radius);
                        out[slot - first] = visible_sky(far + near);
                    }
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

/// The optical depth B(n) = B₀ + B₁·n per unit of the blocked fractions: B₀ = K₀ Σ β_j and
/// B₁ = K₁ Σ β_j u_j. A lone far occluder's β(n) = β max(n·u, 0) projects onto the first
/// spherical harmonics as β (1/4 + n·u / 2); the factors are fitted to brute-force ray casting
/// (the tests' peptide, 1HVR and adenylate kinase, docs/method.md "Ambient occlusion").
const DEPTH_PER_BLOCKED: f32 = 0.1;
const SLOPE_PER_BLOCKED: f32 = 0.25;

/// |B₁| at most this times B₀: exp(−B(n)) then passes 1 on the side facing away from one-sided
/// occluders (which the shading clamps), as the fit asked for (held to B₀ itself, the mean
/// error against ray casting grew by a third).
const MAX_SLOPE_PER_DEPTH: f32 = 1.5;
/// B₀ past which the sky is taken as wholly blocked: e^{−50} is nothing, and the exponentials
/// below stay finite (m − B₀ <= B₀ / 2).
const MAX_DEPTH: f32 = 50.0;

/// The first-order spherical harmonics of exp(−B₀ − B₁·n) over the sphere of normals:
/// a = e^{−B₀} sinh m / m and b = −B̂₁ 3 e^{−B₀} (m cosh m − sinh m) / m², m = |B₁|.
fn visible_sky(sums: Sums) -> Occlusion {
    let depth = DEPTH_PER_BLOCKED * sums.blocked;
    if depth.is_nan() || depth >= MAX_DEPTH {
        // No light reaches it (a broken file's heap, where the sums grow without bound).
        return Occlusion { constant: 0.0, linear: Vec3::ZERO };
    }
    let slope = (SLOPE_PER_BLOCKED * sums.towards).clamp_length_max(MAX_SLOPE_PER_DEPTH * depth);
    let m = slope.length();
    if m < 1.0e-3 {
        // sinh m / m -> 1 and the slope's factor -> m: the series' first terms.
        let e = (-depth).exp();
        return Occlusion { constant: e, linear: -e * slope };
    }
    let (up, down) = ((m - depth).exp(), (-m - depth).exp());
    let (sinh, cosh) = (0.5 * (up - down), 0.5 * (up + down));
    let linear = 3.0 * (m * cosh - sinh) / (m * m);
    Occlusion { constant: (sinh / m).min(1.0), linear: -slope.normalize_or_zero() * linear }
}

#[cfg(test)]
mod tests;
