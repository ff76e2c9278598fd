//! Every layout the GPU sees, in one place. Each says which WGSL declaration it mirrors.

use bevy::math::{Mat4, Vec2, Vec4};
use bevy::render::render_resource::{ShaderType, TextureFormat};

/// How atoms are lit; the shaders get the values as the shader defs `SHADING_LIT` and
/// `SHADING_FLAT` (`SHADING_*` in shaders/shading.wgsl); the command line calls them `lit`
/// and `flat`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Shading {
    /// Blinn-Phong with a head light and a little ambient.
    #[default]
    Lit = 0,
    /// The atom colour, unlit.
    Flat = 1,
}

/// One view's camera (or one lens sample of it) for the atom passes. Keep in sync with
/// `ViewParams` in shaders/atoms.wgsl; encase lays out the padding.
#[derive(ShaderType, Clone, Copy, Debug)]
pub struct GpuViewParams {
    /// Projection, view to clip space.
    pub clip_from_view: Mat4,
    /// World to view space.
    pub view_from_world: Mat4,
    /// `SHADING_*` of shaders/shading.wgsl.
    pub shading: u32,
    /// Lens focus distance z_f, Å.
    pub focus_distance: f32,
    /// Lens aperture radius a, Å (0: sharp).
    pub aperture_radius: f32,
    /// The focal-plane overlay: the plane's view depth, Å, and the half-width of its line per
    /// Å of depth (0: no overlay).
    pub focal_plane: Vec2,
}

/// The lens-mask mode's view. Keep in sync with `MaskParams` in shaders/lens_mask_params.wgsl.
#[derive(ShaderType, Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuMaskParams {
    /// Viewport width, pixels.
    pub width: u32,
    /// Viewport height, pixels.
    pub height: u32,
    /// Lens samples N.
    pub samples: u32,
    /// Mask words per fragment, N / 32 rounded up.
    pub words: u32,
    /// Fragment nodes in the pool.
    pub capacity: u32,
    /// Lens points on the pattern's convex hull.
    pub hull: u32,
    /// The first pixel row of the band drawn in this pass.
    pub band_top: u32,
    /// 1: each lens sample looks through its own point of the pixel (antialiasing).
    pub jitter: u32,
    /// The background colour, linear.
    pub background: Vec4,
}

/// The lens-mask mode's counters (`counters` in shaders/lens_mask.wgsl and
/// lens_mask_resolve.wgsl, an array of atomic words indexed by each field's word: the shader
/// defs `LENS_MASK_STAT_*` of [`lens_mask_counter_words`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuLensMaskCounters {
    /// Nodes taken from the pool (it runs past the capacity when fragments are lost).
    pub nodes: u32,
    /// Pixels where lost fragments were composited with scalar coverage.
    pub degraded_pixels: u32,
    /// Fragments that found the pool spent.
    pub lost_fragments: u32,
    /// Fragments listed.
    pub fragments: u32,
    /// The longest list of one pixel.
    pub longest_list: u32,
}

const _: () = assert!(size_of::<GpuLensMaskCounters>() == 20);

/// The word of each counter, as the shaders index `counters`.
pub fn lens_mask_counter_words() -> [(&'static str, u32); 5] {
    let word = |offset: usize| (offset / size_of::<u32>()) as u32;
    [
        ("LENS_MASK_STAT_NODES", word(std::mem::offset_of!(GpuLensMaskCounters, nodes))),
        ("LENS_MASK_STAT_DEGRADED_PIXELS", word(std::mem::offset_of!(GpuLensMaskCounters, degraded_pixels))),
        ("LENS_MASK_STAT_LOST_FRAGMENTS", word(std::mem::offset_of!(GpuLensMaskCounters, lost_fragments))),
        ("LENS_MASK_STAT_FRAGMENTS", word(std::mem::offset_of!(GpuLensMaskCounters, fragments))),
        ("LENS_MASK_STAT_LONGEST_LIST", word(std::mem::offset_of!(GpuLensMaskCounters, longest_list))),
    ]
}

/// The reference's resolve: how many lens samples its sum holds. Keep in sync with
/// `ResolveParams` in shaders/accumulate.wgsl.
#[derive(ShaderType, Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuResolveParams {
    /// Lens samples in the sum.
    pub samples: f32,
    /// To 16 bytes, as uniforms are laid out.
    pub padding: [f32; 3],
}

/// The reference's sample texture, which the sharp pass draws each lens sample into
/// (render/reference/ accumulates it and draws the samples with the shared atom pipeline).
pub const REFERENCE_SAMPLE_FORMAT: TextureFormat = TextureFormat::Rgba16Float;

/// Per atom, `primitives` in shaders/atoms.wgsl: centre (Å, world) and radius (Å).
pub type GpuAtomSphere = Vec4;

/// Per atom, `atom_looks` in shaders/atoms.wgsl: its colour ([`pack_srgb8`]) and its ambient
/// occlusion ([`crate::occlusion::Occlusion::pack_snorm8`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuAtomLook {
    /// sRGB colour, [`pack_srgb8`].
    pub color: u32,
    /// Ambient occlusion, [`crate::occlusion::Occlusion::pack_snorm8`].
    pub occlusion: u32,
}

const _: () = assert!(size_of::<GpuAtomLook>() == 8);

/// Per drawn bond, after the atoms' spheres in `primitives` (shaders/atoms.wgsl): its two atoms
/// (indices of the atom buffers) and its radius, Å ([`crate::representation::style::DrawnBond`]).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuBond {
    /// The atoms it joins.
    pub atoms: [u32; 2],
    /// Its radius, Å.
    pub radius: f32,
    /// To the sphere's 16 bytes, one vec4 read.
    pub padding: u32,
}

// Bonds share the spheres' buffer, one vec4 each.
const _: () = assert!(size_of::<GpuBond>() == size_of::<GpuAtomSphere>());

/// The draw-order entries of bonds carry this bit over their index in `primitives` (atoms'
/// entries are their index), so that one sorted list holds both (shaders/bonds.wgsl
/// `BOND_ORDER_BIT`).
pub const BOND_ORDER_BIT: u32 = 1 << 31;

/// sRGB bytes r, g, b, a as one u32, r lowest (`unpack4x8unorm` order).
pub fn pack_srgb8(rgba: [u8; 4]) -> u32 {
    u32::from_le_bytes(rgba)
}

const _: () = assert!(size_of::<GpuAtomSphere>() == 16);

/// Per row of the lens-averaged normal's fit, `mean_normal_rows` in shaders/lens_average.wgsl:
/// the series' coefficients ([`crate::optics::MeanNormalFit`]), read as three vec4.
pub type GpuMeanNormalRow = [f32; crate::optics::MEAN_NORMAL_TERMS];

// The shader sums two series of degree 5 from three vec4 a row: a change of degree must
// change it too.
const _: () = assert!(size_of::<GpuMeanNormalRow>() == 48);

#[cfg(test)]
mod tests {
    // The uniforms' sizes against their WGSL structs are the naga test's (render/shaders.rs).
    #[test]
    fn colours_pack_red_lowest_as_unpack4x8unorm_reads_them() {
        assert_eq!(super::pack_srgb8([0x11, 0x22, 0x33, 0x44]), 0x4433_2211);
    }
}
