//! The lens-mask mode's pipelines: the occluders, the list build (both over the enlarged
//! atom quads, with the shared atom layouts) and the fullscreen resolve, and the layout of the
//! mode's own buffers (group 2).

use crate::render::draw::draw_order::DrawOrderLayout;
use crate::render::draw::pipeline::ImpostorPipeline;
use crate::render::gpu_types::GpuMaskParams;
use crate::render::shaders::{BONDS, LENS_MASK_RESOLVE_SHADER, LENS_MASK_SHADER, shared_shader_defs};
use bevy::core_pipeline::FullscreenShader;
use bevy::prelude::*;
use bevy::render::render_resource::binding_types::{
    storage_buffer_read_only_sized, storage_buffer_sized, uniform_buffer,
};
use bevy::render::render_resource::*;
use bevy::render::renderer::RenderDevice;
use bevy::shader::ShaderDefVal;

/// The lens-mask pipelines' layouts and shaders.
#[derive(Resource)]
pub struct LensMaskPipelines {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
    pub(super) mask_layout: BindGroupLayoutDescriptor,
    order_layout: BindGroupLayoutDescriptor,
    fullscreen: FullscreenShader,
    /// Whether the build pass may force early depth tests (wgpu's SHADER_EARLY_DEPTH_TEST):
    /// without, hidden fragments are still listed, which costs time, not correctness.
    early_depth_test: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum LensMaskStage {
    Occluders,
    Build(TextureFormat),
    Resolve(TextureFormat),
}

/// A stage's fragment shader and the shader defs of its vertex and fragment stages (besides the
/// shared ones): what `specialize` builds from, and what the shader test validates.
pub fn stage_shaders(
    stage: LensMaskStage,
    bonds: bool,
    early_depth_test: bool,
) -> (Handle<Shader>, Vec<&'static str>, Vec<&'static str>) {
    let vertex: Vec<&'static str> = if bonds { vec![BONDS] } else { vec![] };
    let mut fragment = vertex.clone();
    if matches!(stage, LensMaskStage::Build(_)) && early_depth_test {
        fragment.push("EARLY_DEPTH_TEST");
    }
    let shader = if matches!(stage, LensMaskStage::Resolve(_)) { LENS_MASK_RESOLVE_SHADER } else { LENS_MASK_SHADER };
    (shader, vertex, fragment)
}

/// Every lens-mask pipeline's shaders with their defs, for the shader test (the resolve's
/// vertex stage is Bevy's fullscreen triangle).
#[cfg(test)]
pub fn lens_mask_shader_variants() -> Vec<(Handle<Shader>, Vec<&'static str>)> {
    let format = TextureFormat::Rgba8UnormSrgb;
    let mut variants = Vec::new();
    for stage in [LensMaskStage::Occluders, LensMaskStage::Build(format), LensMaskStage::Resolve(format)] {
        for (bonds, early) in [(false, false), (false, true), (true, false), (true, true)] {
            let (shader, vertex, fragment) = stage_shaders(stage, bonds, early);
            if !matches!(stage, LensMaskStage::Resolve(_)) {
                variants.push((LENS_MASK_SHADER, vertex));
            }
            variants.push((shader, fragment));
        }
    }
    variants
}

/// The occluders' depth buffer (reverse-Z, as the view's).
pub const OCCLUDER_DEPTH_FORMAT: TextureFormat = TextureFormat::Depth32Float;

fn occluder_depth(write: bool) -> DepthStencilState {
    DepthStencilState {
        format: OCCLUDER_DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(if write { CompareFunction::Greater } else { CompareFunction::GreaterEqual }),
        stencil: default(),
        bias: default(),
    }
}

impl SpecializedRenderPipeline for LensMaskPipelines {
    /// The stage, and whether bonds are drawn (the shader def `BONDS`).
    type Key = (LensMaskStage, bool);

    fn specialize(&self, (key, bonds): Self::Key) -> RenderPipelineDescriptor {
        let layout = vec![self.view_layout.clone(), self.atoms_layout.clone(), self.mask_layout.clone()];
        let (fragment_shader, vertex_defs, fragment_defs) = stage_shaders(key, bonds, self.early_depth_test);
        let with_shared = |defs: Vec<&'static str>| {
            let mut defs: Vec<ShaderDefVal> = defs.into_iter().map(Into::into).collect();
            defs.extend(shared_shader_defs());
            defs
        };
        let (vertex_defs, shader_defs) = (with_shared(vertex_defs), with_shared(fragment_defs));
        // The two atom draws: the instanced quads of lens_mask.wgsl.
        let atom_vertex = |entry: &str| VertexState {
            shader: LENS_MASK_SHADER,
            shader_defs: vertex_defs.clone(),
            entry_point: Some(entry.to_string().into()),
            ..default()
        };
        let strip = PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() };
        match key {
            LensMaskStage::Occluders => RenderPipelineDescriptor {
                label: Some("lens_mask_occluders".into()),
                layout,
                vertex: atom_vertex("vs_occluder"),
                primitive: strip,
                depth_stencil: Some(occluder_depth(true)),
                fragment: Some(FragmentState {
                    shader: fragment_shader,
                    shader_defs,
                    entry_point: Some("fs_occluder".into()),
                    targets: vec![],
                }),
                ..default()
            },
            LensMaskStage::Build(format) => RenderPipelineDescriptor {
                label: Some("lens_mask_build".into()),
                layout: [layout, vec![self.order_layout.clone()]].concat(),
                vertex: atom_vertex("vs_main"),
                primitive: strip,
                depth_stencil: Some(occluder_depth(false)),
                fragment: Some(FragmentState {
                    shader: fragment_shader,
                    shader_defs,
                    entry_point: Some("fs_build".into()),
                    // The fragments write storage buffers only.
                    targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::empty() })],
                }),
                ..default()
            },
            LensMaskStage::Resolve(format) => RenderPipelineDescriptor {
                label: Some("lens_mask_resolve".into()),
                layout,
                vertex: self.fullscreen.to_vertex_state(),
                fragment: Some(FragmentState {
                    shader: fragment_shader,
                    shader_defs,
                    entry_point: Some("fs_resolve".into()),
                    targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::ALL })],
                }),
                ..default()
            },
        }
    }
}

/// Creates the lens-mask layouts (at start-up).
pub fn init_lens_mask_pipelines(
    mut commands: Commands,
    impostor: Res<ImpostorPipeline>,
    order_layout: Res<DrawOrderLayout>,
    fullscreen: Res<FullscreenShader>,
    device: Res<RenderDevice>,
) {
    let mask_layout = BindGroupLayoutDescriptor::new(
        "lens_mask_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::FRAGMENT,
            (
                // The build's vertex stage reads the jitter switch.
                uniform_buffer::<GpuMaskParams>(true).visibility(ShaderStages::VERTEX_FRAGMENT),
                storage_buffer_read_only_sized(false, None),
                storage_buffer_read_only_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_sized(false, None),
            ),
        ),
    );
    let (view_layout, atoms_layout) = impostor.layouts();
    commands.insert_resource(LensMaskPipelines {
        view_layout,
        atoms_layout,
        mask_layout,
        order_layout: order_layout.0.clone(),
        fullscreen: fullscreen.clone(),
        early_depth_test: device.features().contains(WgpuFeatures::SHADER_EARLY_DEPTH_TEST),
    });
}
