//! Exact lens-sample depth of field from one draw of the enlarged impostors
//! (lens_mask.wgsl, lens_mask_resolve.wgsl beside this file): every fragment carries the mask of
//! the lens samples whose rays pass through its atom and joins its pixel's list; a fullscreen
//! pass resolves the lists per lens sample, nearest entry first, as the accumulation reference
//! with the same samples does, in one geometry pass instead of one sharp render per sample.
//!
//! Memory is bounded and sized from the view: the node pool holds
//! [`LensMaskBudget`] fragments per pixel of the view, within the device's storage binding
//! limit and [`POOL_BYTES`]. When that is less than the whole view needs, the view is drawn in
//! horizontal bands, each built and resolved before the next reuses the pool and the per-pixel
//! buffers (which hold one band). Fragments that find the pool spent degrade gracefully (see
//! the shaders) and are counted in [`LensMaskStats`], which captured frames carry and the
//! window reads back; a view without a set budget then grows its pool.

pub mod gpu;
pub(crate) mod pipeline;
mod pool;
mod stats;

pub use pipeline::{LensMaskPipelines, init_lens_mask_pipelines};
pub use pool::POOL_BYTES;
pub use stats::{
    LensMaskReadout, LensMaskReports, collect_captured_stats, publish_lens_mask_readouts, read_lens_mask_stats,
    request_captured_stats,
};

use crate::optics::DofMode;
use crate::optics::lens_pattern::{convex_hull, lens_grid};
use crate::optics::{MAX_LENS_MASK_SAMPLES, fibonacci_disc, pixel_jitter};
use crate::primitive::{Kind, KindSet};
use crate::render::capture::CaptureSystems;
use crate::render::dof::{DepthOfFieldSettings, PixelJitter};
use crate::render::draw::QUAD_VERTICES;
use crate::render::draw::draw_order::DrawOrders;
use crate::render::draw::pipeline::init_primitive_pipeline;
use crate::render::draw::primitives::{GpuPrimitives, scene_kinds};
use crate::render::draw::views::{AtomDraw, AtomView};
use crate::render::view::{plain_texture, remove_with};
use bevy::asset::embedded_asset;
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::GpuResourceAppExt;
use bevy::render::camera::ExtractedCamera;
use bevy::render::extract_component::ExtractComponent;
use bevy::render::extract_component::ExtractComponentPlugin;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::view::ViewTarget;
use bevy::render::{Render, RenderApp, RenderStartup, RenderSystems};
use bevy::shader::load_shader_library;
use gpu::GpuMaskParams;
use pipeline::{LensMaskStage, OCCLUDER_DEPTH_FORMAT};
use pool::{LOST_BYTES_PER_PIXEL, Pool, mask_words, pool_for};
use stats::{COUNTER_BYTES, READBACK_COPIED, READBACK_IDLE};
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, AtomicU32, Ordering};

/// Put on a camera in the lens-mask mode to set its pool: fragments per pixel of the view (on
/// average; a pixel's list may be longer). Without it, [`LensMaskBudget::DEFAULT`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, ExtractComponent)]
pub struct LensMaskBudget(pub u32);

impl LensMaskBudget {
    /// The pool without a set budget: 16 fragments per pixel.
    pub const DEFAULT: LensMaskBudget = LensMaskBudget(16);
    /// Without a set budget, a view that lost fragments grows its pool up to this (memory stays
    /// bounded: larger budgets draw the view in more bands).
    pub const MAX_GROWN: u32 = 1024;
}

/// The lens-mask mode: its per-view pool and pipelines, its two passes, and the readout of what
/// it counted (published to the main world each frame, `LensMaskReadout`).
pub struct LensMaskPlugin;

impl Plugin for LensMaskPlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "lens_mask.wgsl");
        embedded_asset!(app, "lens_mask_resolve.wgsl");
        load_shader_library!(app, "lens_mask_params.wgsl");
        load_shader_library!(app, "lens_mask_bindings.wgsl");
        let reports = LensMaskReports::default();
        app.add_plugins(ExtractComponentPlugin::<LensMaskBudget>::default())
            .insert_resource(reports.clone())
            .add_systems(PreUpdate, publish_lens_mask_readouts);
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<DepthOfFieldSettings, LensMask>);
        render_app
            .insert_resource(reports)
            .init_gpu_resource::<SpecializedRenderPipelines<LensMaskPipelines>>()
            .add_systems(RenderStartup, init_lens_mask_pipelines.after(init_primitive_pipeline))
            .add_systems(
                Render,
                (
                    prepare_lens_masks.in_set(RenderSystems::PrepareResources),
                    read_lens_mask_stats.in_set(RenderSystems::Cleanup),
                    request_captured_stats.in_set(CaptureSystems::Map),
                    collect_captured_stats.in_set(CaptureSystems::Collect),
                ),
            )
            .add_systems(Core3d, lens_mask_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// A view's lens-mask buffers and pipelines.
#[derive(Component)]
pub struct LensMask {
    size: UVec2,
    samples: u32,
    pool: Pool,
    heads: Buffer,
    lost: Buffer,
    counters: Buffer,
    params_buffer: Buffer,
    /// What `params_buffer` holds (for its first band), rewritten only when it changes.
    params: GpuMaskParams,
    occluders: TextureView,
    /// The counters of a frame (shaders' `counters`), copied when `readback` is idle.
    stats_readback: Buffer,
    readback: Arc<AtomicU8>,
    /// The budget this view grew to after losing fragments (no budget set).
    grown_budget: AtomicU32,
    budget_set: bool,
    group: BindGroup,
    /// The occluders' pipelines, one for each kind that occludes and the scene has.
    occluder_pipelines: Occluders,
    build_pipeline: CachedRenderPipelineId,
    resolve_pipeline: CachedRenderPipelineId,
}

/// The occluders' pipelines, by kind.
type Occluders = [Option<CachedRenderPipelineId>; Kind::COUNT];

/// What `prepare_lens_masks` reads of a view.
type LensMaskView<'a> = (
    Entity,
    &'a ExtractedCamera,
    &'a ViewTarget,
    Option<&'a DepthOfFieldSettings>,
    Option<&'a LensMaskBudget>,
    Option<&'a mut LensMask>,
    Has<PixelJitter>,
);

/// Sizes and fills each lens-mask view's buffers for this frame (pool, pattern, parameters).
pub fn prepare_lens_masks(
    mut commands: Commands,
    views: Query<LensMaskView>,
    pipelines: Res<LensMaskPipelines>,
    mut specialized: ResMut<SpecializedRenderPipelines<LensMaskPipelines>>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
    atoms: Option<Res<GpuPrimitives>>,
) {
    let kinds = scene_kinds(atoms.as_deref());
    for (entity, camera, target, dof, budget, existing, jitter) in views {
        let Some(dof) = dof.filter(|d| d.mode == DofMode::LensMask) else {
            if existing.is_some() {
                commands.entity(entity).remove::<LensMask>();
            }
            continue;
        };
        let Some(size) = camera.physical_viewport_size.filter(|s| s.x > 0 && s.y > 0) else { continue };
        let samples = dof.samples.clamp(1, MAX_LENS_MASK_SAMPLES);
        let max_binding = device.limits().max_storage_buffer_binding_size;
        // A set budget holds; otherwise the default, or what the view grew to (carried over when
        // the buffers are made anew).
        let grown_budget =
            existing.as_ref().map_or(LensMaskBudget::DEFAULT.0, |m| m.grown_budget.load(Ordering::Relaxed));
        let budget_set = budget.is_some();
        let pool = pool_for(size, samples, budget.map_or(grown_budget, |b| b.0), max_binding);
        let format = target.main_texture_format();
        let mut specialize = |stage, kinds| specialized.specialize(&pipeline_cache, &pipelines, (stage, kinds));
        let occluder_pipeline: Occluders = Kind::ALL.map(|kind| {
            (kind.info().occludes && kinds.contains(kind))
                .then(|| specialize(LensMaskStage::Occluders, KindSet::only(kind)))
        });
        let build_pipeline = specialize(LensMaskStage::Build(format), kinds);
        let resolve_pipeline = specialize(LensMaskStage::Resolve(format), kinds);
        let mut params = GpuMaskParams {
            width: size.x,
            height: size.y,
            samples,
            words: mask_words(samples),
            capacity: pool.capacity,
            hull: 0,
            band_top: 0,
            jitter: jitter as u32,
            background: super::camera::extracted_background(camera).to_vec4(),
        };
        match existing {
            Some(mut mask) if mask.size == size && mask.samples == samples && mask.pool == pool => {
                (mask.occluder_pipelines, mask.build_pipeline, mask.resolve_pipeline) =
                    (occluder_pipeline, build_pipeline, resolve_pipeline);
                mask.budget_set = budget_set;
                params.hull = mask.params.hull;
                if params != mask.params {
                    queue.write_buffer(&mask.params_buffer, 0, &band_params(params, pool));
                    mask.params = params;
                }
            }
            _ => {
                let mut mask = allocate(&device, &queue, &pipeline_cache, &pipelines, params, pool);
                (mask.occluder_pipelines, mask.build_pipeline, mask.resolve_pipeline) =
                    (occluder_pipeline, build_pipeline, resolve_pipeline);
                (mask.grown_budget, mask.budget_set) = (AtomicU32::new(grown_budget), budget_set);
                commands.entity(entity).insert(mask);
            }
        }
    }
}

/// Uniform offsets are aligned to this.
const PARAMS_STRIDE: usize = 256;

/// The parameters of each band, `PARAMS_STRIDE` apart.
fn band_params(params: GpuMaskParams, pool: Pool) -> Vec<u8> {
    (0..params.height.div_ceil(pool.band_rows))
        .flat_map(|band| {
            let mut bytes = bytemuck::bytes_of(&GpuMaskParams { band_top: band * pool.band_rows, ..params }).to_vec();
            bytes.resize(PARAMS_STRIDE, 0);
            bytes
        })
        .collect()
}

fn allocate(
    device: &RenderDevice,
    queue: &RenderQueue,
    pipeline_cache: &PipelineCache,
    pipelines: &LensMaskPipelines,
    params: GpuMaskParams,
    pool: Pool,
) -> LensMask {
    let size = UVec2::new(params.width, params.height);
    let band_pixels = size.x as u64 * pool.band_rows as u64;
    let buffer = |label, bytes: u64, usage| {
        device.create_buffer(&BufferDescriptor { label: Some(label), size: bytes, usage, mapped_at_creation: false })
    };
    let storage = BufferUsages::STORAGE | BufferUsages::COPY_DST;
    let capacity = pool.capacity as u64;
    let heads = buffer("lens_mask_heads", band_pixels * 4, storage);
    let links = buffer("lens_mask_links", capacity * 8, storage);
    let masks = buffer("lens_mask_masks", capacity * 4 * params.words as u64, storage);
    let counters = buffer("lens_mask_counters", COUNTER_BYTES, storage | BufferUsages::COPY_SRC);
    let lost = buffer("lens_mask_lost", band_pixels * LOST_BYTES_PER_PIXEL, storage);
    let stats_readback =
        buffer("lens_mask_stats_readback", COUNTER_BYTES, BufferUsages::COPY_DST | BufferUsages::MAP_READ);
    // The reference's lens points, sorted into the shader's grid, then the hull's points, then
    // where in its pixel each sorted sample looks when the view antialiases (the reference's
    // jitter of the same lens point).
    let lens_points = fibonacci_disc(params.samples as usize);
    let (order, cell_starts) = lens_grid(&lens_points);
    let mut pattern: Vec<[f32; 2]> = order.iter().map(|&i| lens_points[i].to_array()).collect();
    let hull = convex_hull(&pattern);
    pattern.extend(&hull);
    pattern.extend(order.iter().map(|&i| pixel_jitter(i as u32).to_array()));
    let params = GpuMaskParams { hull: hull.len() as u32, ..params };
    let bands = band_params(params, pool);
    let params_buffer = buffer("lens_mask_params", bands.len() as u64, BufferUsages::UNIFORM | BufferUsages::COPY_DST);
    queue.write_buffer(&params_buffer, 0, &bands);
    let occluders = device
        .create_texture(&plain_texture(
            "lens_mask_occluders",
            size,
            OCCLUDER_DEPTH_FORMAT,
            TextureUsages::RENDER_ATTACHMENT,
        ))
        .create_view(&default());
    let pattern_buffer = buffer("lens_mask_pattern", (pattern.len() * 8) as u64, storage);
    queue.write_buffer(&pattern_buffer, 0, bytemuck::cast_slice(&pattern));
    let cells_buffer = buffer("lens_mask_cells", (cell_starts.len() * 4) as u64, storage);
    queue.write_buffer(&cells_buffer, 0, bytemuck::cast_slice(&cell_starts));
    let group = device.create_bind_group(
        "lens_mask_bind_group",
        &pipeline_cache.get_bind_group_layout(&pipelines.mask_layout),
        &BindGroupEntries::sequential((
            BindingResource::Buffer(BufferBinding {
                buffer: &params_buffer,
                offset: 0,
                size: std::num::NonZeroU64::new(size_of::<GpuMaskParams>() as u64),
            }),
            pattern_buffer.as_entire_binding(),
            cells_buffer.as_entire_binding(),
            heads.as_entire_binding(),
            links.as_entire_binding(),
            masks.as_entire_binding(),
            counters.as_entire_binding(),
            lost.as_entire_binding(),
        )),
    );
    LensMask {
        size,
        samples: params.samples,
        pool,
        heads,
        lost,
        counters,
        params_buffer,
        params,
        occluders,
        stats_readback,
        readback: Arc::new(AtomicU8::new(READBACK_IDLE)),
        grown_budget: AtomicU32::new(LensMaskBudget::DEFAULT.0),
        budget_set: false,
        group,
        occluder_pipelines: [None; Kind::COUNT],
        build_pipeline: CachedRenderPipelineId::INVALID,
        resolve_pipeline: CachedRenderPipelineId::INVALID,
    }
}

/// Draws the lens-mask views: the list build, then the resolve, band by band.
pub fn lens_mask_pass(
    view: ViewQuery<(&ViewTarget, &AtomView, &LensMask)>,
    orders: Res<DrawOrders>,
    draw: AtomDraw,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, atom_view, mask) = view.into_inner();
    let Some((atoms, view_bind_group)) = draw.inputs() else { return };
    let pipeline_cache = &draw.pipeline_cache;
    // Each occluding kind's pipeline with its primitives, once every one is compiled.
    let occluder = |kind: Kind| match mask.occluder_pipelines[kind as usize] {
        Some(id) => Some(Some((pipeline_cache.get_render_pipeline(id)?, atoms.layout.range(kind)))),
        None => Some(None),
    };
    let occluders = Kind::ALL.map(occluder);
    let (true, Some(build), Some(resolve), Some(order)) = (
        occluders.iter().all(Option::is_some),
        pipeline_cache.get_render_pipeline(mask.build_pipeline),
        pipeline_cache.get_render_pipeline(mask.resolve_pipeline),
        orders.for_view(view_entity, atom_view.primitives),
    ) else {
        return;
    };
    let encoder = ctx.command_encoder();
    encoder.clear_buffer(&mask.counters, 0, None);
    let occluder_attachment = |load| {
        Some(RenderPassDepthStencilAttachment {
            view: &mask.occluders,
            depth_ops: Some(Operations { load, store: StoreOp::Store }),
            stencil_ops: None,
        })
    };
    {
        let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
            label: Some("lens_mask_occluders"),
            depth_stencil_attachment: occluder_attachment(LoadOp::Clear(0.0)),
            ..default()
        });
        pass.set_bind_group(0, view_bind_group, &[atom_view.uniform_offset]);
        pass.set_bind_group(1, &atoms.bind_group, &[]);
        pass.set_bind_group(2, &mask.group, &[0]);
        for (occluder, range) in occluders.into_iter().flatten().flatten().filter(|(_, r)| !r.is_empty()) {
            pass.set_pipeline(occluder);
            pass.draw(0..QUAD_VERTICES, range);
        }
    }
    let UVec2 { x: width, y: height } = mask.size;
    for top in (0..height).step_by(mask.pool.band_rows as usize) {
        let rows = mask.pool.band_rows.min(height - top);
        let encoder = ctx.command_encoder();
        encoder.clear_buffer(&mask.heads, 0, None);
        encoder.clear_buffer(&mask.lost, 0, None);
        // The pool's node counter; the statistics after it run on.
        encoder.clear_buffer(&mask.counters, 0, Some(4));
        let band = [(top / mask.pool.band_rows) * PARAMS_STRIDE as u32];
        if atoms.primitive_count() > 0 {
            let mut pass = ctx.command_encoder().begin_render_pass(&RenderPassDescriptor {
                label: Some("lens_mask_build"),
                color_attachments: &[Some(RenderPassColorAttachment {
                    view: target.main_texture_view(),
                    depth_slice: None,
                    resolve_target: None,
                    ops: Operations { load: LoadOp::Load, store: StoreOp::Store },
                })],
                depth_stencil_attachment: occluder_attachment(LoadOp::Load),
                ..default()
            });
            pass.set_scissor_rect(0, top, width, rows);
            pass.set_pipeline(build);
            pass.set_bind_group(0, view_bind_group, &[atom_view.uniform_offset]);
            pass.set_bind_group(1, &atoms.bind_group, &[]);
            pass.set_bind_group(2, &mask.group, &band);
            pass.set_bind_group(3, order, &[]);
            // The order lists every primitive (and the halos).
            pass.draw(0..QUAD_VERTICES, 0..atom_view.primitives);
        }
        let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
            label: Some("lens_mask_resolve"),
            color_attachments: &[Some(target.get_color_attachment())],
            ..default()
        });
        pass.set_scissor_rect(0, top, width, rows);
        pass.set_render_pipeline(resolve);
        pass.set_bind_group(0, view_bind_group, &[atom_view.uniform_offset]);
        pass.set_bind_group(1, &atoms.bind_group, &[]);
        pass.set_bind_group(2, &mask.group, &band);
        pass.draw(0..3, 0..1);
    }
    if mask.readback.compare_exchange(READBACK_IDLE, READBACK_COPIED, Ordering::AcqRel, Ordering::Acquire).is_ok() {
        ctx.command_encoder().copy_buffer_to_buffer(&mask.counters, 0, &mask.stats_readback, 0, COUNTER_BYTES);
    }
    draw.drawn(view_entity, atoms.primitive_count());
}
