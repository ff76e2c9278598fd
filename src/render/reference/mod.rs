//! The accumulation reference (docs/method.md "The reference"): the sharp scene rendered once
//! per lens sample, each from a point of the lens disc with a sheared frustum so the focal
//! plane stays put (`optics::lens_sample_camera`), averaged in linear colour. The physically
//! correct ground truth, and the "final quality" mode for recordings.
//!
//! The running sum lives in a pair of 32-bit float textures per view, kept across frames:
//! headless renders draw every sample in one frame; in the window a few samples are added per
//! frame while the view stands still, and the sum restarts when anything changes.

pub mod gpu;

use crate::optics::{DofMode, fibonacci_disc, jitter_projection, lens_sample_camera, pixel_jitter};
use crate::render::dof::{DepthOfFieldSettings, PixelJitter};
use crate::render::draw::QUAD_VERTICES;
use crate::render::draw::pipeline::{OpaquePipelines, PrimitivePass, PrimitivePipeline, PrimitivePipelineKey};
use crate::render::draw::primitives::{GpuPrimitives, scene_kinds};
use crate::render::draw::views::{
    AtomDraw, AtomViewSystems, PrimitiveViewUniforms, focal_plane_overlay, outline_params, view_params,
};
use crate::render::view::{MoleculeView, plain_texture, remove_with};
use bevy::asset::{embedded_asset, load_embedded_asset};
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::FullscreenShader;
use bevy::core_pipeline::core_3d::CORE_3D_DEPTH_FORMAT;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::GpuResourceAppExt;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_resource::binding_types::{texture_2d, uniform_buffer};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::view::{ExtractedView, ViewTarget};
use bevy::render::{Render, RenderApp, RenderStartup, RenderSystems};
use gpu::{GpuResolveParams, REFERENCE_SAMPLE_FORMAT};
use std::hash::{Hash, Hasher};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

/// The reference's accumulate and resolve pipelines.
#[derive(Resource)]
pub struct ReferencePipelines {
    layout: BindGroupLayoutDescriptor,
    fullscreen: FullscreenShader,
    /// accumulate.wgsl, beside this file.
    shader: Handle<Shader>,
}

/// Which fullscreen step of the reference a pipeline runs.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum ReferenceStage {
    /// Sum + sample -> other sum.
    Accumulate,
    /// Sum / count -> the view.
    Resolve(TextureFormat),
}

impl SpecializedRenderPipeline for ReferencePipelines {
    type Key = ReferenceStage;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let (entry_point, format) = match key {
            ReferenceStage::Accumulate => ("fs_accumulate", ReferenceAccumulation::SUM_FORMAT),
            ReferenceStage::Resolve(format) => ("fs_resolve", format),
        };
        RenderPipelineDescriptor {
            label: Some(format!("reference_{entry_point}").into()),
            layout: vec![self.layout.clone()],
            vertex: self.fullscreen.to_vertex_state(),
            fragment: Some(FragmentState {
                shader: self.shader.clone(),
                entry_point: Some(entry_point.into()),
                targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::ALL })],
                ..default()
            }),
            ..default()
        }
    }
}

/// The reference's shaders (accumulate.wgsl, no defs) and its uniform layout, for the shader
/// test.
#[cfg(test)]
pub fn reference_shader_checks() -> crate::render::shaders::ShaderChecks {
    let layouts = vec![("ResolveParams", GpuResolveParams::min_size().get())];
    crate::render::shaders::ShaderChecks { variants: vec![("accumulate.wgsl", vec![])], layouts }
}

/// Creates the reference's layout (at start-up).
pub fn init_reference_pipelines(
    mut commands: Commands,
    fullscreen: Res<FullscreenShader>,
    asset_server: Res<AssetServer>,
) {
    let unfilterable = TextureSampleType::Float { filterable: false };
    let layout = BindGroupLayoutDescriptor::new(
        "reference_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::FRAGMENT,
            (texture_2d(unfilterable), texture_2d(unfilterable), uniform_buffer::<GpuResolveParams>(false)),
        ),
    );
    let shader = load_embedded_asset!(asset_server.as_ref(), "accumulate.wgsl");
    commands.insert_resource(ReferencePipelines { layout, fullscreen: fullscreen.clone(), shader });
}

/// The lens samples summed so far into the image being drawn, shared by the main and render
/// worlds: a headless render that draws its samples over several updates reports it as its
/// progress.
#[derive(Resource, Clone, Debug, Default)]
pub struct ReferenceProgress(pub Arc<AtomicU32>);

/// The accumulation reference: its sum, its lens-sample cameras and its pass.
pub struct ReferencePlugin;

impl Plugin for ReferencePlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "accumulate.wgsl");
        let progress = ReferenceProgress::default();
        app.insert_resource(progress.clone());
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.insert_resource(progress);
        render_app
            .world_mut()
            .add_observer(remove_with::<DepthOfFieldSettings, (ReferenceAccumulation, ReferencePasses)>);
        render_app
            .init_gpu_resource::<SpecializedRenderPipelines<ReferencePipelines>>()
            .add_systems(RenderStartup, init_reference_pipelines)
            .add_systems(
                Render,
                (
                    prepare_reference_accumulation
                        .in_set(RenderSystems::PrepareResources)
                        .before(AtomViewSystems::Start),
                    prepare_reference_samples.in_set(AtomViewSystems::AddCameras),
                ),
            )
            .add_systems(Core3d, reference_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// A view's running sum of lens samples.
#[derive(Component)]
pub struct ReferenceAccumulation {
    size: UVec2,
    sums: [TextureView; 2],
    sample: TextureView,
    depth: TextureView,
    /// Bind groups reading sum `i` (and the sample), for accumulating and resolving.
    groups: [BindGroup; 2],
    resolve_uniform: Buffer,
    accumulate_pipeline: CachedRenderPipelineId,
    resolve_pipeline: CachedRenderPipelineId,
    key: u64,
    /// The sum texture holding the samples before this frame's.
    source: usize,
    /// This frame draws samples `first..done`.
    first: u32,
    done: u32,
    total: u32,
    background: LinearRgba,
    /// Set by the pass once it has drawn this frame's samples. A frame whose pipelines were
    /// still compiling draws nothing, and its samples are drawn the next frame instead of
    /// being counted as done.
    drawn: AtomicBool,
}

impl ReferenceAccumulation {
    const SUM_FORMAT: TextureFormat = TextureFormat::Rgba32Float;

    fn complete(&self) -> bool {
        self.done == self.total
    }
}

/// The sharp pass of each lens sample drawn this frame: the pipeline drawing into the sample
/// texture and each sample camera's slot in the shared view uniforms.
#[derive(Component)]
pub struct ReferencePasses {
    sample_pipelines: OpaquePipelines,
    sample_offsets: Vec<u32>,
    /// Whether the samples draw the primitives' halos (outlines).
    outlined: bool,
}

/// Adds the cameras of this frame's lens samples (docs/method.md "The reference": the eye
/// moved across the lens, the frustum sheared to keep the focal plane; with [`PixelJitter`]
/// also moved within the pixel) to the shared view uniforms.
pub fn prepare_reference_samples(
    mut commands: Commands,
    views: Query<(
        Entity,
        &ExtractedView,
        &MoleculeView,
        &DepthOfFieldSettings,
        &ReferenceAccumulation,
        Has<PixelJitter>,
    )>,
    mut uniforms: ResMut<PrimitiveViewUniforms>,
    pipeline: Res<PrimitivePipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<PrimitivePipeline>>,
    pipeline_cache: Res<PipelineCache>,
    atoms: Option<Res<GpuPrimitives>>,
    mut pattern: Local<(u32, Vec<Vec2>)>,
) {
    let kinds = scene_kinds(atoms.as_deref());
    for (entity, view, settings, dof, accumulation, jitter) in &views {
        if pattern.0 != dof.samples {
            *pattern = (dof.samples, fibonacci_disc(dof.samples as usize));
        }
        let view_from_world = view.world_from_view.to_matrix().inverse();
        let overlay = focal_plane_overlay(settings, Some(dof), view.clip_from_view, view.viewport.w);
        // Every sample sees the halos of the view's own eye: one geometry for the lens.
        let outline = outline_params(view, settings, atoms.as_deref());
        let sample_offsets = (accumulation.first..accumulation.done)
            .map(|i| {
                let sample = pattern.1[i as usize] * dof.lens.aperture_radius;
                let (v, mut c) =
                    lens_sample_camera(view_from_world, view.clip_from_view, sample, dof.lens.focus_distance);
                if jitter {
                    // The image moves the other way from where the sample looks.
                    c = jitter_projection(c, -pixel_jitter(i), view.viewport.zw().as_vec2());
                }
                uniforms.push(&view_params(v, c, settings, None, overlay, outline))
            })
            .collect();
        let key =
            PrimitivePipelineKey { format: REFERENCE_SAMPLE_FORMAT, samples: 1, variant: PrimitivePass::Sharp, kinds };
        let sample_pipelines = OpaquePipelines::specialize(&mut pipelines, &pipeline_cache, &pipeline, key);
        let outlined = settings.outline.is_some();
        commands.entity(entity).insert(ReferencePasses { sample_pipelines, sample_offsets, outlined });
    }
}

/// Everything that, when it changes, invalidates the sum.
fn accumulation_key(
    view: &ExtractedView,
    settings: &MoleculeView,
    dof: &DepthOfFieldSettings,
    atoms: Option<&GpuPrimitives>,
    size: UVec2,
    background: LinearRgba,
    jitter: bool,
) -> u64 {
    let mut hasher = std::hash::DefaultHasher::new();
    let floats =
        view.world_from_view.to_matrix().to_cols_array().into_iter().chain(view.clip_from_view.to_cols_array());
    let floats = floats.chain([dof.lens.focus_distance, dof.lens.aperture_radius]).chain(background.to_f32_array());
    floats.for_each(|f| f.to_bits().hash(&mut hasher));
    (settings.shading, dof.samples, size, jitter).hash(&mut hasher);
    settings.outline.map(|o| (o.width_pixels.to_bits(), o.color, o.depth_jump.to_bits())).hash(&mut hasher);
    atoms.map(|a| (a.revision, a.layout)).hash(&mut hasher);
    hasher.finish()
}

/// Allocates each reference view's sample and sum textures and its lens-sample cameras.
pub fn prepare_reference_accumulation(
    mut commands: Commands,
    mut views: Query<(
        Entity,
        &ExtractedView,
        &ExtractedCamera,
        &ViewTarget,
        &MoleculeView,
        Option<&DepthOfFieldSettings>,
        Option<&mut ReferenceAccumulation>,
        Has<PixelJitter>,
    )>,
    atoms: Option<Res<GpuPrimitives>>,
    pipelines: Res<ReferencePipelines>,
    mut specialized: ResMut<SpecializedRenderPipelines<ReferencePipelines>>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    for (entity, view, camera, target, settings, dof, accumulation, jitter) in &mut views {
        let Some(dof) = dof.filter(|d| d.mode == DofMode::Reference) else {
            if accumulation.is_some() {
                commands.entity(entity).remove::<(ReferenceAccumulation, ReferencePasses)>();
            }
            continue;
        };
        let Some(size) = camera.physical_viewport_size.filter(|s| s.x > 0 && s.y > 0) else { continue };
        let background = super::camera::extracted_background(camera);
        let key = accumulation_key(view, settings, dof, atoms.as_deref(), size, background, jitter);
        let resolve_pipeline =
            specialized.specialize(&pipeline_cache, &pipelines, ReferenceStage::Resolve(target.main_texture_format()));
        let mut fresh = None;
        let accumulation = match accumulation {
            Some(a) if a.size == size => a.into_inner(),
            _ => {
                let accumulate_pipeline =
                    specialized.specialize(&pipeline_cache, &pipelines, ReferenceStage::Accumulate);
                fresh.insert(allocate(&device, &pipeline_cache, &pipelines.layout, size, accumulate_pipeline))
            }
        };
        accumulation.resolve_pipeline = resolve_pipeline;
        let drawn = accumulation.drawn.swap(false, Ordering::Relaxed);
        if accumulation.key != key || accumulation.total != dof.samples {
            (accumulation.key, accumulation.source, accumulation.first, accumulation.done) = (key, 0, 0, 0);
        } else if drawn {
            // Last frame's samples each moved the sum to the other texture.
            accumulation.source ^= ((accumulation.done - accumulation.first) & 1) as usize;
        } else {
            accumulation.done = accumulation.first;
        }
        accumulation.total = dof.samples;
        accumulation.background = background;
        accumulation.first = accumulation.done;
        accumulation.done = (accumulation.done + dof.samples_per_frame).min(dof.samples);
        queue.write_buffer(
            &accumulation.resolve_uniform,
            0,
            bytemuck::bytes_of(&GpuResolveParams { samples: accumulation.done as f32, padding: [0.0; 3] }),
        );
        if let Some(fresh) = fresh {
            commands.entity(entity).insert(fresh);
        }
    }
}

fn allocate(
    device: &RenderDevice,
    pipeline_cache: &PipelineCache,
    layout: &BindGroupLayoutDescriptor,
    size: UVec2,
    accumulate_pipeline: CachedRenderPipelineId,
) -> ReferenceAccumulation {
    let texture = |label, format, usage| {
        device.create_texture(&plain_texture(label, size, format, usage)).create_view(&TextureViewDescriptor::default())
    };
    let readable = TextureUsages::RENDER_ATTACHMENT | TextureUsages::TEXTURE_BINDING;
    let sums = [
        texture("reference_sum_a", ReferenceAccumulation::SUM_FORMAT, readable),
        texture("reference_sum_b", ReferenceAccumulation::SUM_FORMAT, readable),
    ];
    let sample = texture("reference_sample", REFERENCE_SAMPLE_FORMAT, readable);
    let depth = texture("reference_sample_depth", CORE_3D_DEPTH_FORMAT, TextureUsages::RENDER_ATTACHMENT);
    let resolve_uniform = device.create_buffer(&BufferDescriptor {
        label: Some("reference_resolve"),
        size: size_of::<GpuResolveParams>() as u64,
        usage: BufferUsages::UNIFORM | BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let layout = pipeline_cache.get_bind_group_layout(layout);
    let group = |i: usize| {
        device.create_bind_group(
            "reference_bind_group",
            &layout,
            &BindGroupEntries::sequential((&sums[i], &sample, resolve_uniform.as_entire_binding())),
        )
    };
    let groups = [group(0), group(1)];
    ReferenceAccumulation {
        size,
        sums,
        sample,
        depth,
        groups,
        resolve_uniform,
        accumulate_pipeline,
        resolve_pipeline: CachedRenderPipelineId::INVALID,
        key: 0,
        source: 0,
        first: 0,
        done: 0,
        total: 0,
        background: LinearRgba::BLACK,
        drawn: AtomicBool::new(false),
    }
}

/// Draws the reference: each lens sample through the sharp pass, summed, then resolved.
pub fn reference_pass(
    view: ViewQuery<(&ViewTarget, &ReferencePasses, &ReferenceAccumulation)>,
    draw: AtomDraw,
    progress: Res<ReferenceProgress>,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, passes, accumulation) = view.into_inner();
    let ReferencePasses { sample_pipelines, sample_offsets, outlined } = passes;
    let Some((atoms, view_bind_group)) = draw.inputs() else { return };
    let pipeline_cache = &draw.pipeline_cache;
    let (Some(sample_draws), Some(accumulate), Some(resolve)) = (
        sample_pipelines.draws(pipeline_cache, atoms, *outlined),
        pipeline_cache.get_render_pipeline(accumulation.accumulate_pipeline),
        pipeline_cache.get_render_pipeline(accumulation.resolve_pipeline),
    ) else {
        return;
    };
    let encoder = ctx.command_encoder();
    fn color(view: &TextureView, clear: LinearRgba) -> RenderPassColorAttachment<'_> {
        RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: Operations { load: LoadOp::Clear(clear.into()), store: StoreOp::Store },
        }
    }
    let fullscreen = |encoder: &mut CommandEncoder, label, target: &TextureView, pipeline, group: &BindGroup| {
        let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(color(target, LinearRgba::NONE))],
            ..default()
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    };
    let mut source = accumulation.source;
    if accumulation.first == 0 {
        // A new sum starts from zero.
        encoder.begin_render_pass(&RenderPassDescriptor {
            label: Some("reference_clear"),
            color_attachments: &[Some(color(&accumulation.sums[source], LinearRgba::NONE))],
            ..default()
        });
    }
    for &offset in sample_offsets {
        {
            let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
                label: Some("reference_sample"),
                color_attachments: &[Some(color(&accumulation.sample, accumulation.background))],
                depth_stencil_attachment: Some(RenderPassDepthStencilAttachment {
                    view: &accumulation.depth,
                    depth_ops: Some(Operations { load: LoadOp::Clear(0.0), store: StoreOp::Discard }),
                    stencil_ops: None,
                }),
                ..default()
            });
            if atoms.primitive_count() > 0 {
                pass.set_bind_group(0, view_bind_group, &[offset]);
                pass.set_bind_group(1, &atoms.bind_group, &[]);
                for (pipeline, instances) in sample_draws.iter().flatten() {
                    pass.set_pipeline(pipeline);
                    pass.draw(0..QUAD_VERTICES, instances.clone());
                }
            }
        }
        fullscreen(
            encoder,
            "reference_accumulate",
            &accumulation.sums[1 - source],
            accumulate,
            &accumulation.groups[source],
        );
        source = 1 - source;
    }
    let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
        label: Some("reference_resolve"),
        color_attachments: &[Some(target.get_color_attachment())],
        ..default()
    });
    pass.set_render_pipeline(resolve);
    pass.set_bind_group(0, &accumulation.groups[source], &[]);
    pass.draw(0..3, 0..1);
    accumulation.drawn.store(true, Ordering::Relaxed);
    progress.0.store(accumulation.done, Ordering::Relaxed);
    if accumulation.complete() {
        draw.drawn(view_entity, atoms.primitive_count());
    }
}
