//! Every layout the GPU sees, in one place. Each says which WGSL declaration it mirrors.

use bevy::math::{Mat4, Vec2, Vec4};
use bevy::render::render_resource::ShaderType;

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
/// `ViewParams` in shaders/primitives.wgsl; encase lays out the padding.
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
    /// The view depths (near, far), Å, of the centres of the primitives whose cores this
    /// camera draws ([`ALL_DEPTHS`]: all; coverage's coarse layers draw a part each).
    pub depth_range: Vec2,
    /// The outlines' halos ([`crate::optics::outline`]).
    pub outline: GpuOutline,
}

/// How a view builds its outlines' halos, `OutlineParams` in shaders/primitives.wgsl: the same for
/// the view and each of its lens samples, so that every sample sees one geometry.
#[derive(ShaderType, Clone, Copy, Debug, PartialEq)]
pub struct GpuOutline {
    /// The eye the halos are seen from (the view's own, at the lens centre), world, Å; w: the
    /// depth jump, Å.
    pub eye: Vec4,
    /// The outline's width as an angle from the eye, radians.
    pub angle: f32,
    /// Its colour, [`pack_srgb8`].
    pub color: u32,
    /// The first halo: primitive `first + k` is primitive k's halo, so `first` is the count
    /// of primitives (`u32::MAX` without outlines: no primitive is a halo).
    pub first: u32,
}

impl GpuOutline {
    /// No outlines.
    pub const NONE: GpuOutline = GpuOutline { eye: Vec4::ZERO, angle: 0.0, color: 0, first: u32::MAX };
}

/// [`GpuViewParams::depth_range`] that holds every depth.
pub const ALL_DEPTHS: Vec2 = Vec2::new(-f32::MAX, f32::MAX);

/// Per atom (and cartoon node), `looks` in shaders/primitives.wgsl: its colour
/// ([`pack_srgb8`]; the alpha byte [`SURFACE_ALPHA`] or [`JOINT_ALPHA`]) and its ambient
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

/// The alpha byte of an atom's colour, and of a cartoon node that is the tube's surface.
pub const SURFACE_ALPHA: u8 = 255;
/// The alpha byte of a cartoon node that only fills a joint between two segments
/// ([`crate::representation::cartoon::CartoonNode::joint`]): coverage draws its core, not its
/// shell (shaders/primitives.wgsl `is_joint`).
pub const JOINT_ALPHA: u8 = 0;

/// sRGB bytes r, g, b, a as one u32, r lowest (`unpack4x8unorm` order).
pub fn pack_srgb8(rgba: [u8; 4]) -> u32 {
    u32::from_le_bytes(rgba)
}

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
