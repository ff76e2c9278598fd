//! Molecular surfaces as signed distance fields on a regular grid (plain Rust): the
//! solvent-excluded surface ([`ses`]) that a probe sphere rolling over the atoms' van der Waals
//! spheres traces, from the exact distance transform of the solvent-accessible volume
//! ([`edt`]), as EDTSurf and NGL build theirs, with the distances refined between grid points.

pub mod edt;
pub mod ses;

use glam::{Vec3, Vec4};

/// The most grid points a surface may take: at the peak of its build each holds the accessible
/// distance, its atom, whether the probe reaches it, the two transforms' distances and nearest
/// points, and the surface's distance (29 bytes: 928 MiB at the limit).
pub const MAX_GRID_POINTS: usize = 1 << 25;

/// A surface's signed distance on a regular grid: point (i, j, k) lies at `origin + spacing (i,
/// j, k)`; x runs fastest.
#[derive(Clone, Debug)]
pub struct SurfaceField {
    /// The first grid point, Å.
    pub origin: Vec3,
    /// Between grid points, Å.
    pub spacing: f32,
    /// Points along x, y and z.
    pub dims: [usize; 3],
    /// The signed distance to the surface, Å (negative inside; far outside a bound, not the
    /// distance).
    pub values: Vec<f32>,
    /// Per point the atom (index of the input) of the surface nearest it, for the surface's
    /// colour: for points near the surface outside it the atom whose accessible sphere is
    /// nearest, for the rest that of the nearest such point (`u32::MAX`: none).
    pub nearest: Vec<u32>,
}

impl SurfaceField {
    /// The field at `p` (trilinear between grid points), if `p` lies in the grid: the surface
    /// is its zero level set (`primitive::surface`).
    pub fn at(&self, p: Vec3) -> Option<f32> {
        let g = (p - self.origin) / self.spacing;
        let max = Vec3::new(self.dims[0] as f32, self.dims[1] as f32, self.dims[2] as f32) - 1.0;
        if g.cmplt(Vec3::ZERO).any() || g.cmpgt(max).any() {
            return None;
        }
        let base = g.floor().min(max - 1.0).max(Vec3::ZERO);
        let t = g - base;
        let [i, j, k] = [base.x as usize, base.y as usize, base.z as usize];
        let value = |di: usize, dj: usize, dk: usize| {
            self.values[(i + di) + self.dims[0] * ((j + dj) + self.dims[1] * (k + dk))]
        };
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let plane = |dk| {
            let y0 = lerp(value(0, 0, dk), value(1, 0, dk), t.x);
            let y1 = lerp(value(0, 1, dk), value(1, 1, dk), t.x);
            lerp(y0, y1, t.y)
        };
        Some(lerp(plane(0), plane(1), t.z))
    }
}

impl SurfaceField {
    /// The atom nearest `p` as its nearest grid point (or one around it) has it.
    pub fn nearest_at(&self, p: Vec3) -> Option<u32> {
        let g = ((p - self.origin) / self.spacing).round();
        let max = Vec3::from(self.dims.map(|n| n as f32)) - 1.0;
        let c = g.clamp(Vec3::ZERO, max);
        let [nx, ny, nz] = self.dims;
        let (x, y, z) = (c.x as usize, c.y as usize, c.z as usize);
        // The point itself first, then its neighbours.
        let around = [(0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)];
        around.iter().find_map(|&(dx, dy, dz): &(isize, isize, isize)| {
            let (i, j, k) = (x.checked_add_signed(dx)?, y.checked_add_signed(dy)?, z.checked_add_signed(dz)?);
            (i < nx && j < ny && k < nz).then(|| self.nearest[i + nx * (j + ny * k)]).filter(|&a| a != u32::MAX)
        })
    }
}

/// Why a surface cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SurfaceError {
    /// The probe's radius is outside 0..=10 Å.
    #[error("the probe radius must be between 0 and 10 Å, not {0}")]
    Probe(f32),
    /// The grid spacing is outside 0.1..=5 Å.
    #[error("the surface resolution must be between 0.1 and 5 Å, not {0}")]
    Resolution(f32),
    /// No atoms to wrap.
    #[error("the surface has no atoms")]
    NoAtoms,
    /// The grid would hold too many points.
    #[error(
        "a surface of these atoms at {resolution} Å takes {points} grid points, more than {MAX_GRID_POINTS}: use a coarser --surface-resolution (at least {coarsest:.2} Å)"
    )]
    TooLarge {
        /// The resolution asked for, Å.
        resolution: f32,
        /// The grid points it would take.
        points: usize,
        /// The finest resolution that fits, Å.
        coarsest: f32,
    },
}

/// The grid spacing a surface of `atoms` atoms is built at by default, Å: Mol*'s choice, 0.5 Å
/// up to 20,000 atoms, 0.8 Å to 100,000, 1.3 Å to 500,000, coarser beyond.
pub fn default_resolution(atoms: usize) -> f32 {
    match atoms {
        0..=20_000 => 0.5,
        20_001..=100_000 => 0.8,
        100_001..=500_000 => 1.3,
        _ => 2.0,
    }
}

/// The grid that holds every sphere (centre, radius) grown by `pad`, at `spacing`: its origin
/// and points along each axis, or why it cannot be.
fn grid_for(spheres: &[Vec4], pad: f32, spacing: f32) -> Result<(Vec3, [usize; 3]), SurfaceError> {
    if spheres.is_empty() {
        return Err(SurfaceError::NoAtoms);
    }
    let (mut low, mut high) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for s in spheres {
        low = low.min(s.truncate() - (s.w + pad));
        high = high.max(s.truncate() + (s.w + pad));
    }
    let extent = high - low;
    let points = |spacing: f32| (extent / spacing).ceil().as_dvec3() + 1.0;
    let n = points(spacing);
    let count = n.x * n.y * n.z;
    if !count.is_finite() || count > MAX_GRID_POINTS as f64 {
        let coarsest = spacing * (count / MAX_GRID_POINTS as f64).cbrt() as f32 * 1.01;
        return Err(SurfaceError::TooLarge {
            resolution: spacing,
            points: count.min(usize::MAX as f64) as usize,
            coarsest,
        });
    }
    Ok((low, [n.x as usize, n.y as usize, n.z as usize]))
}
