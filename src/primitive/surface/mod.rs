//! The surface kind: molecular surfaces (the signed distance grids of [`crate::surface`]) drawn
//! as the zero level set of the field's trilinear interpolant, ray-marched per fragment
//! (`surface.wgsl`, its passes' hooks `surface_kind.wgsl`). That interpolant is the surface's
//! one shape: the sharp pass, every lens sample of the reference and of lens-mask, and picking
//! ([`surface_hit`]) march the same field, so each ray meets the surface where it truly meets it.
//!
//! On the GPU every surface's grid lies in one 3D texture atlas (the distance as 16-bit floats,
//! filtered by the sampler, and each point's nearest atom's colour) at its own offset
//! ([`Atlas`]). Its primitives are of two sorts:
//! - *tiles*, blocks of [`TILE`]³ cells where the field changes sign: the sharp pass, the
//!   reference and lens-mask draw them, each fragment marching its tile only;
//! - two *whole* records per surface, near and far, which only coverage draws: each pixel's
//!   fragment traces a few of its lens rays through the whole grid, the near record's those
//!   that meet the surface before the focal plane, the far one's the rest (docs/method.md
//!   "Surfaces").
//!
//! Each record names its surface's [`GpuSurfaceHeader`], stored in the primitive buffer after
//! every primitive. Ambient occlusion shades a surface from its own field (crevices dark);
//! lens-mask's occluders do not draw it.

mod hit;

pub use hit::surface_hit;

use super::{KindHooks, KindInfo};
use crate::surface::SurfaceField;

/// Its registration.
pub const KIND: KindInfo = KindInfo {
    name: "surface",
    libraries: &[
        (0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a12, "surface.wgsl", include_str!("surface.wgsl")),
        (0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a13, "surface_kind.wgsl", include_str!("surface_kind.wgsl")),
    ],
    hooks: KindHooks { module: "molfocus::surface_kind", prefix: "", types: "", constants: &[] },
    defs: &[],
    occludes: false,
};

/// Its constants as the shaders take them (`molfocus::surface`).
pub fn shader_defs() -> Vec<super::ShaderDef> {
    let per_mille = |x: f32| (x * 1000.0).round() as u32;
    let def = |name: &str, value| super::ShaderDef::UInt(name.into(), value);
    vec![
        def("SURFACE_TILE", TILE),
        def("SURFACE_WHOLE", WHOLE),
        def("SURFACE_NEAR", NEAR),
        def("SURFACE_STEP_PERMILLE", per_mille(hit::STEP_SCALE)),
        def("SURFACE_MIN_STEP_PERMILLE", per_mille(hit::MIN_STEP)),
        def("SURFACE_REFINE_STEPS", hit::REFINE_STEPS),
        def("SURFACE_COVERAGE_RAYS", COVERAGE_RAYS),
    ]
}

/// The lens rays coverage traces per pixel through a surface (`surface_kind.wgsl`).
pub const COVERAGE_RAYS: u32 = 32;

/// Cells along each edge of a tile (its samples: one more).
pub const TILE: u32 = 64;
/// A record's header word with this bit set is one of its surface's whole records: the far
/// one, or with [`NEAR`] the near one.
pub const WHOLE: u32 = 1 << 31;
/// With [`WHOLE`]: the near whole record.
pub const NEAR: u32 = 1 << 30;
/// The largest atlas (and grid) along any axis: the 3D texture size every Vulkan device takes.
pub const ATLAS_LIMIT: u32 = 2048;

/// A surface primitive's record, `primitives` in shaders/primitives.wgsl: a tile's first cell
/// (grid coordinates) and its surface's header (the primitive buffer's index; [`WHOLE`] set for
/// the whole records, [`NEAR`] for the near one, whose cell is 0).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuSurfaceRecord {
    /// The tile's first cell.
    pub cell: [u32; 3],
    /// The header's index, with [`WHOLE`] and [`NEAR`] for the whole records.
    pub header: u32,
}

const _: () = assert!(size_of::<GpuSurfaceRecord>() == size_of::<super::sphere::GpuSphere>());

/// A surface's grid as the shaders read it, two records of the primitive buffer: its first
/// point (Å, world) and spacing, and per axis its offset in the atlas and its points
/// (`offset | points << 16`), and whether it is shaded by its own ambient occlusion.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuSurfaceHeader {
    /// The grid's first point, Å.
    pub origin: [f32; 3],
    /// Between grid points, Å.
    pub spacing: f32,
    /// Per axis, the atlas offset and the points.
    pub placed: [u32; 3],
    /// 1 where the surface is shaded by its own ambient occlusion.
    pub occluded: u32,
}

/// Records a header takes.
pub const HEADER_RECORDS: u32 = 2;
const _: () = assert!(size_of::<GpuSurfaceHeader>() == HEADER_RECORDS as usize * size_of::<GpuSurfaceRecord>());

impl GpuSurfaceHeader {
    /// The header of `field`, placed at `offset` in the atlas.
    pub fn new(field: &SurfaceField, offset: [u32; 3], occluded: bool) -> GpuSurfaceHeader {
        let placed = std::array::from_fn(|a| offset[a] | (field.dims[a] as u32) << 16);
        GpuSurfaceHeader { origin: field.origin.to_array(), spacing: field.spacing, placed, occluded: occluded as u32 }
    }
}

/// The tiles of `field` that the surface passes through, by first cell: those whose samples
/// hold both signs (a trilinear cell whose corners share a sign keeps it throughout).
pub fn tiles(field: &SurfaceField) -> Vec<[u32; 3]> {
    let [nx, ny, nz] = field.dims;
    let cells = field.dims.map(|n| n.saturating_sub(1));
    let count = cells.map(|c| c.div_ceil(TILE as usize));
    let mut out = Vec::new();
    for bz in 0..count[2] {
        for by in 0..count[1] {
            for bx in 0..count[0] {
                let first = [bx, by, bz].map(|b| b * TILE as usize);
                let (mut inside, mut outside) = (false, false);
                'points: for z in first[2]..(first[2] + TILE as usize + 1).min(nz) {
                    for y in first[1]..(first[1] + TILE as usize + 1).min(ny) {
                        let row = nx * (y + ny * z);
                        for x in first[0]..(first[0] + TILE as usize + 1).min(nx) {
                            let v = field.values[row + x];
                            inside |= v < 0.0;
                            outside |= v >= 0.0;
                            if inside && outside {
                                break 'points;
                            }
                        }
                    }
                }
                if inside && outside {
                    out.push(first.map(|c| c as u32));
                }
            }
        }
    }
    out
}

/// Where each surface's grid lies in the atlas: grids side by side along z, in columns along x
/// once a column reaches the limit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Atlas {
    /// The atlas's size, texels per axis (at least 1).
    pub dims: [u32; 3],
    /// Each grid's offset.
    pub offsets: Vec<[u32; 3]>,
}

/// Why the surfaces do not fit the atlas.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the surfaces' grids ({points} points along one axis) do not fit a {ATLAS_LIMIT}³ texture: use a coarser --surface-resolution"
)]
pub struct AtlasFull {
    /// The longest side that did not fit.
    pub points: u32,
}

impl Atlas {
    /// Places grids of these sizes.
    pub fn pack(grids: &[[usize; 3]]) -> Result<Atlas, AtlasFull> {
        let mut offsets = Vec::with_capacity(grids.len());
        let (mut x, mut z, mut column) = (0u32, 0u32, 0u32);
        let mut dims = [1u32; 3];
        for g in grids {
            let [gx, gy, gz] = g.map(|n| n as u32);
            if let Some(&points) = [gx, gy, gz].iter().find(|&&n| n > ATLAS_LIMIT) {
                return Err(AtlasFull { points });
            }
            if z + gz > ATLAS_LIMIT {
                x += column;
                z = 0;
                column = 0;
            }
            if x + gx > ATLAS_LIMIT {
                return Err(AtlasFull { points: x + gx });
            }
            offsets.push([x, 0, z]);
            column = column.max(gx);
            z += gz;
            dims = [dims[0].max(x + gx), dims[1].max(gy), dims[2].max(z)];
        }
        Ok(Atlas { dims, offsets })
    }

    /// Texels.
    pub fn texels(&self) -> usize {
        self.dims.iter().map(|&d| d as usize).product()
    }

    /// Copies each grid's points, as `point` gives them (grid, point index), into an atlas of
    /// `empty` elsewhere.
    pub fn fill<T: Copy>(&self, grids: &[[usize; 3]], empty: T, point: impl Fn(usize, usize) -> T) -> Vec<T> {
        let [ax, ay, _] = self.dims.map(|d| d as usize);
        let mut out = vec![empty; self.texels()];
        for (s, (g, offset)) in grids.iter().zip(&self.offsets).enumerate() {
            let [ox, oy, oz] = offset.map(|o| o as usize);
            for z in 0..g[2] {
                for y in 0..g[1] {
                    let row = ox + ax * ((oy + y) + ay * (oz + z));
                    let first = g[0] * (y + g[1] * z);
                    for x in 0..g[0] {
                        out[row + x] = point(s, first + x);
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec3, Vec4};

    #[test]
    fn the_tiles_hold_the_surface_and_nothing_else() {
        // Two atoms 90 Å apart along x: tiles along the grid, the surface in those of the atoms.
        let atoms = [Vec4::new(0.0, 0.0, 0.0, 1.7), Vec4::new(90.0, 0.0, 0.0, 1.7)];
        let field = crate::surface::ses::solvent_excluded(&atoms, 1.4, 0.5).unwrap();
        let tiles = tiles(&field);
        let tile_of = |x: f32| ((x - field.origin.x) / field.spacing) as u32 / TILE * TILE;
        assert!((field.dims[0] - 1).div_ceil(TILE as usize) >= 3, "tiles between the atoms");
        assert_eq!(tiles, vec![[tile_of(0.0), 0, 0], [tile_of(90.0), 0, 0]]);
        // Every grid point within a hair of either sphere lies in a tile.
        let in_tile = |g: [usize; 3]| {
            tiles.iter().any(|b| (0..3).all(|a| g[a] >= b[a] as usize && g[a] <= (b[a] + TILE) as usize))
        };
        let [nx, ny, nz] = field.dims;
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let p = field.origin + field.spacing * Vec3::new(x as f32, y as f32, z as f32);
                    if atoms.iter().any(|a| (p.distance(a.truncate()) - 1.7).abs() < 0.05) {
                        assert!(in_tile([x, y, z]), "{p}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_atlas_places_grids_apart_and_refuses_what_does_not_fit() {
        let grids = [[10, 20, 1500], [30, 5, 1000], [4, 4, 4]];
        let atlas = Atlas::pack(&grids).unwrap();
        assert_eq!(atlas.offsets, vec![[0, 0, 0], [10, 0, 0], [10, 0, 1000]]);
        assert_eq!(atlas.dims, [40, 20, 1500]);
        let filled = atlas.fill(&grids, 0u32, |s, i| 1 + s as u32 * 100_000 + i as u32);
        let at = |x: usize, y: usize, z: usize| filled[x + 40 * (y + 20 * z)];
        assert_eq!(at(0, 0, 0), 1);
        assert_eq!(at(11, 1, 2), 100_001 + 1 + 30 * (1 + 5 * 2));
        assert_eq!(at(35, 19, 1499), 0);
        assert!(Atlas::pack(&[[3000, 1, 1]]).is_err());
        assert!(Atlas::pack(&[[1500, 1, 2000], [1500, 1, 2000]]).is_err());
    }
}
