//! The reference's GPU layouts.

use bevy::render::render_resource::{ShaderType, TextureFormat};

/// The reference's resolve: how many lens samples its sum holds. Keep in sync with
/// `ResolveParams` in accumulate.wgsl.
#[derive(ShaderType, Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuResolveParams {
    /// Lens samples in the sum.
    pub samples: f32,
    /// To 16 bytes, as uniforms are laid out.
    pub padding: [f32; 3],
}

/// The reference's sample texture, which the sharp pass draws each lens sample into
/// (render/reference/ accumulates it and draws the samples with the shared primitive pipeline).
pub const REFERENCE_SAMPLE_FORMAT: TextureFormat = TextureFormat::Rgba16Float;
