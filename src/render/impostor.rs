//! The sharp impostor pass: one instanced draw of view-facing quads, one per atom, in
//! Bevy's `Core3d` schedule right after the opaque mesh pass and sharing its colour and
//! depth attachments. The fragment shader (shaders/impostor.wgsl) ray-casts each sphere and
//! writes its exact depth, so atoms and Bevy meshes occlude each other correctly.

use super::atoms::{AtomBindGroupLayout, GpuAtoms};
use super::gpu_types::GpuViewParams;
use super::shaders::IMPOSTOR_SHADER;
use super::{DrawnFrames, MoleculeView};
use bevy::core_pipeline::core_3d::CORE_3D_DEPTH_FORMAT;
use bevy::platform::collections::HashSet;
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_resource::binding_types::uniform_buffer;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::view::{ExtractedView, Msaa, ViewDepthTexture, ViewTarget};
use std::sync::Mutex;
use std::sync::atomic::Ordering;

#[derive(Resource)]
pub struct ImpostorPipeline {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct ImpostorPipelineKey {
    format: TextureFormat,
    samples: u32,
}

impl SpecializedRenderPipeline for ImpostorPipeline {
    type Key = ImpostorPipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        RenderPipelineDescriptor {
            label: Some("impostor_pipeline".into()),
            layout: vec![self.view_layout.clone(), self.atoms_layout.clone()],
            vertex: VertexState { shader: IMPOSTOR_SHADER, entry_point: Some("vs_main".into()), ..default() },
            primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
            depth_stencil: Some(DepthStencilState {
                format: CORE_3D_DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                // Reverse-Z: nearer is greater.
                depth_compare: Some(CompareFunction::GreaterEqual),
                stencil: default(),
                bias: default(),
            }),
            multisample: MultisampleState { count: key.samples, ..default() },
            fragment: Some(FragmentState {
                shader: IMPOSTOR_SHADER,
                entry_point: Some("fs_main".into()),
                targets: vec![Some(ColorTargetState { format: key.format, blend: None, write_mask: ColorWrites::ALL })],
                ..default()
            }),
            ..default()
        }
    }
}

pub fn init_impostor_pipeline(mut commands: Commands) {
    let view_layout = BindGroupLayoutDescriptor::new(
        "impostor_view_layout",
        &BindGroupLayoutEntries::single(ShaderStages::VERTEX_FRAGMENT, uniform_buffer::<GpuViewParams>(true)),
    );
    let atoms_layout = BindGroupLayoutDescriptor::new(
        "atom_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::VERTEX_FRAGMENT,
            (
                binding_types::storage_buffer_read_only_sized(false, None),
                binding_types::storage_buffer_read_only_sized(false, None),
            ),
        ),
    );
    commands.insert_resource(AtomBindGroupLayout(atoms_layout.clone()));
    commands.insert_resource(ImpostorPipeline { view_layout, atoms_layout });
}

/// The cameras of all views this frame, one dynamic-offset slot each.
#[derive(Resource, Default)]
pub struct ImpostorViewUniforms {
    buffer: DynamicUniformBuffer<GpuViewParams>,
    bind_group: Option<BindGroup>,
}

#[derive(Component)]
pub struct ImpostorView {
    uniform_offset: u32,
    pipeline: CachedRenderPipelineId,
}

/// Which views the impostor pass drew into this frame (a capture is only complete once its
/// view was drawn with a compiled pipeline).
#[derive(Resource, Default)]
pub struct ImpostorDrawLog(pub Mutex<HashSet<Entity>>);

/// The matrices of a view as the impostor shaders use them.
pub fn view_params(view: &ExtractedView, settings: &MoleculeView) -> GpuViewParams {
    GpuViewParams {
        clip_from_view: view.clip_from_view,
        view_from_world: view.world_from_view.to_matrix().inverse(),
        shading: settings.shading as u32,
    }
}

pub fn prepare_impostor_views(
    mut commands: Commands,
    views: Query<(Entity, &ExtractedView, &ViewTarget, &Msaa, &MoleculeView)>,
    mut uniforms: ResMut<ImpostorViewUniforms>,
    pipeline: Res<ImpostorPipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<ImpostorPipeline>>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    uniforms.buffer.clear();
    for (entity, view, target, msaa, settings) in &views {
        let uniform_offset = uniforms.buffer.push(&view_params(view, settings));
        let key = ImpostorPipelineKey { format: target.main_texture_format(), samples: msaa.samples() };
        let pipeline = pipelines.specialize(&pipeline_cache, &pipeline, key);
        commands.entity(entity).insert(ImpostorView { uniform_offset, pipeline });
    }
    uniforms.buffer.write_buffer(&device, &queue);
    let layout = pipeline_cache.get_bind_group_layout(&pipeline.view_layout);
    uniforms.bind_group = uniforms.buffer.binding().map(|binding| {
        device.create_bind_group("impostor_view_bind_group", &layout, &BindGroupEntries::single(binding))
    });
}

pub fn impostor_pass(
    view: ViewQuery<(&ViewTarget, &ViewDepthTexture, &ImpostorView, &ExtractedCamera)>,
    atoms: Option<Res<GpuAtoms>>,
    uniforms: Res<ImpostorViewUniforms>,
    pipeline_cache: Res<PipelineCache>,
    draw_log: Res<ImpostorDrawLog>,
    drawn_frames: Res<DrawnFrames>,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, depth, impostor, camera) = view.into_inner();
    let (Some(atoms), Some(view_bind_group)) = (atoms, uniforms.bind_group.as_ref()) else { return };
    let Some(pipeline) = pipeline_cache.get_render_pipeline(impostor.pipeline) else { return };
    if atoms.count > 0 {
        let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
            label: Some("impostor_pass"),
            color_attachments: &[Some(target.get_color_attachment())],
            depth_stencil_attachment: Some(depth.get_attachment(StoreOp::Store)),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some(viewport) = camera.viewport.as_ref() {
            pass.set_camera_viewport(viewport);
        }
        pass.set_render_pipeline(pipeline);
        pass.set_bind_group(0, view_bind_group, &[impostor.uniform_offset]);
        pass.set_bind_group(1, &atoms.bind_group, &[]);
        pass.draw(0..4, 0..atoms.count);
        drawn_frames.0.fetch_add(1, Ordering::Relaxed);
    }
    draw_log.0.lock().unwrap_or_else(|e| e.into_inner()).insert(view_entity);
}
