//! The lens-mask mode's pipelines: the occluders, the list build (both over the enlarged
//! atom quads, with the shared atom layouts) and the fullscreen resolve, and the layout of the
//! mode's own buffers (group 2).

use super::gpu::GpuMaskParams;
use super::gpu::lens_mask_shader_defs;
use crate::primitive::KindSet;
use crate::render::draw::draw_order::DrawOrderLayout;
use crate::render::draw::pipeline::PrimitivePipeline;
use crate::render::shaders::shared_shader_defs;
use bevy::asset::load_embedded_asset;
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
    /// lens_mask.wgsl and lens_mask_resolve.wgsl, as [`LensMaskShader`] orders them.
    shaders: [Handle<Shader>; 2],
}

impl LensMaskPipelines {
    fn shader(&self, shader: LensMaskShader) -> Handle<Shader> {
        self.shaders[shader as usize].clone()
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum LensMaskStage {
    Occluders,
    Build(TextureFormat),
    Resolve(TextureFormat),
}

/// The lens-mask mode's two shaders, beside this file.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum LensMaskShader {
    /// lens_mask.wgsl: the occluders and the list build.
    Build,
    /// lens_mask_resolve.wgsl: the fullscreen resolve.
    Resolve,
}

#[cfg(test)]
impl LensMaskShader {
    /// Its WGSL file, beside this file (the shader test finds it by name).
    pub const fn file(self) -> &'static str {
        match self {
            LensMaskShader::Build => "lens_mask.wgsl",
            LensMaskShader::Resolve => "lens_mask_resolve.wgsl",
        }
    }
}

/// A stage's shaders and every shader def of its vertex and fragment stages: what
/// `specialize` builds from, and what the shader test validates. The vertex stage of the
/// occluders and the build is [`LensMaskShader::Build`]'s; the resolve's is Bevy's fullscreen
/// triangle.
pub struct StageShaders {
    /// The fragment stage's shader.
    pub fragment: LensMaskShader,
    /// The vertex stage's defs.
    pub vertex_defs: Vec<ShaderDefVal>,
    /// The fragment stage's defs.
    pub fragment_defs: Vec<ShaderDefVal>,
}

/// The shaders of `stage`, for `kinds`, with or without forced early depth tests.
pub fn stage_shaders(stage: LensMaskStage, kinds: KindSet, early_depth_test: bool) -> StageShaders {
    let mut fragment = vec![];
    if matches!(stage, LensMaskStage::Build(_)) && early_depth_test {
        fragment.push("EARLY_DEPTH_TEST");
    }
    let with_shared = |defs: Vec<&'static str>| {
        let mut defs: Vec<ShaderDefVal> = defs.into_iter().map(Into::into).collect();
        defs.extend(kinds.defs().into_iter().map(Into::into));
        defs.extend(shared_shader_defs());
        defs.extend(lens_mask_shader_defs());
        defs
    };
    let shader =
        if matches!(stage, LensMaskStage::Resolve(_)) { LensMaskShader::Resolve } else { LensMaskShader::Build };
    StageShaders { fragment: shader, vertex_defs: with_shared(vec![]), fragment_defs: with_shared(fragment) }
}

/// Every lens-mask pipeline's shaders with their defs, and the mode's uniform layouts, for
/// the shader test.
#[cfg(test)]
pub fn lens_mask_shader_checks() -> crate::render::shaders::ShaderChecks {
    use super::gpu::GpuMaskParams;
    let format = TextureFormat::Rgba8UnormSrgb;
    let mut variants = Vec::new();
    for stage in [LensMaskStage::Occluders, LensMaskStage::Build(format), LensMaskStage::Resolve(format)] {
        for (kinds, early) in KindSet::all_sets().flat_map(|k| [(k, false), (k, true)]) {
            let shaders = stage_shaders(stage, kinds, early);
            if !matches!(stage, LensMaskStage::Resolve(_)) {
                variants.push((LensMaskShader::Build.file(), shaders.vertex_defs));
            }
            variants.push((shaders.fragment.file(), shaders.fragment_defs));
        }
    }
    let layouts = vec![("MaskParams", GpuMaskParams::min_size().get())];
    crate::render::shaders::ShaderChecks { variants, layouts }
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
    /// The stage, and the kinds drawn ([`KindSet::defs`]).
    type Key = (LensMaskStage, KindSet);

    fn specialize(&self, (key, kinds): Self::Key) -> RenderPipelineDescriptor {
        let layout = vec![self.view_layout.clone(), self.atoms_layout.clone(), self.mask_layout.clone()];
        let StageShaders { fragment, vertex_defs, fragment_defs: shader_defs } =
            stage_shaders(key, kinds, self.early_depth_test);
        let fragment_shader = self.shader(fragment);
        // The two atom draws: the instanced quads of lens_mask.wgsl.
        let atom_vertex = |entry: &str| VertexState {
            shader: self.shader(LensMaskShader::Build),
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
    impostor: Res<PrimitivePipeline>,
    order_layout: Res<DrawOrderLayout>,
    fullscreen: Res<FullscreenShader>,
    device: Res<RenderDevice>,
    asset_server: Res<AssetServer>,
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
        shaders: [
            load_embedded_asset!(asset_server.as_ref(), "lens_mask.wgsl"),
            load_embedded_asset!(asset_server.as_ref(), "lens_mask_resolve.wgsl"),
        ],
    });
}
