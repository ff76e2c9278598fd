//! Every layout the GPU sees, in one place. Each says which WGSL declaration it mirrors.

use bevy::math::{Mat4, Vec2, Vec4};
use bevy::render::render_resource::{ShaderType, TextureFormat};

/// How atoms are lit. Keep in sync with `SHADING_*` in shaders/shading.wgsl.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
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
    pub clip_from_view: Mat4,
    pub view_from_world: Mat4,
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
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub words: u32,
    pub capacity: u32,
    pub hull: u32,
    pub band_top: u32,
    /// 1: each lens sample looks through its own point of the pixel (antialiasing).
    pub jitter: u32,
    pub background: Vec4,
}

const _: () = assert!(size_of::<GpuMaskParams>() == 48);

/// The reference's sample texture, which the sharp pass draws each lens sample into
/// (render/reference.rs accumulates it, render/impostor.rs draws it).
pub const REFERENCE_SAMPLE_FORMAT: TextureFormat = TextureFormat::Rgba16Float;

/// Per atom, `atom_spheres` in shaders/atoms.wgsl: centre (Å, world) and radius (Å).
pub type GpuAtomSphere = Vec4;

/// Per atom, `atom_looks` in shaders/atoms.wgsl: its colour ([`pack_srgb8`]) and its ambient
/// occlusion ([`crate::occlusion::Occlusion::pack_snorm8`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuAtomLook {
    pub color: u32,
    pub occlusion: u32,
}

const _: () = assert!(size_of::<GpuAtomLook>() == 8);

/// sRGB bytes r, g, b, a as one u32, r lowest (`unpack4x8unorm` order).
pub fn pack_srgb8(rgba: [u8; 4]) -> u32 {
    u32::from_le_bytes(rgba)
}

const _: () = assert!(size_of::<GpuAtomSphere>() == 16);

#[cfg(test)]
mod tests {
    /// The uniform sizes the WGSL structs have (std140-like uniform layout: two mat4x4, three
    /// scalars, a vec2 aligned to 8, the struct rounded up to 16; eight u32 and a vec4).
    #[test]
    fn uniform_layouts_have_their_wgsl_sizes() {
        use bevy::render::render_resource::ShaderType;
        assert_eq!(super::GpuViewParams::min_size().get(), 160);
        assert_eq!(super::GpuMaskParams::min_size().get(), 48);
    }

    #[test]
    fn colours_pack_red_lowest_as_unpack4x8unorm_reads_them() {
        assert_eq!(super::pack_srgb8([0x11, 0x22, 0x33, 0x44]), 0x4433_2211);
    }
}
