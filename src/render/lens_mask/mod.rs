//! Exact lens-sample depth of field from one draw of the enlarged impostors
//! (shaders/lens_mask.wgsl, shaders/lens_mask_resolve.wgsl): every fragment carries the mask of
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

use crate::optics::DofMode;
use crate::optics::lens_pattern::{convex_hull, lens_grid};
use crate::optics::{MAX_LENS_MASK_SAMPLES, fibonacci_disc, pixel_jitter};
use crate::render::dof::{DepthOfFieldSettings, PixelJitter};
use crate::render::draw::draw_order::{DrawOrderLayout, DrawOrders};
use crate::render::draw::pipeline::{ImpostorPipeline, init_impostor_pipeline};
use crate::render::draw::views::{AtomDraw, AtomView};
use crate::render::gpu_types::{GpuLensMaskCounters, GpuMaskParams};
use crate::render::shaders::{LENS_MASK_RESOLVE_SHADER, LENS_MASK_SHADER, shared_shader_defs};
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::FullscreenShader;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::extract_component::ExtractComponent;
use bevy::render::extract_component::ExtractComponentPlugin;
use bevy::render::render_resource::binding_types::{
    storage_buffer_read_only_sized, storage_buffer_sized, uniform_buffer,
};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::sync_world::MainEntity;
use bevy::render::view::ViewTarget;
use bevy::render::{Render, RenderApp, RenderStartup, RenderSystems};
use std::sync::atomic::{AtomicU8, AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

/// The node pool's memory at most, all its buffers together.
pub const POOL_BYTES: u64 = 512 << 20;

/// Put on a camera in the lens-mask mode to set its pool: fragments per pixel of the view (on
/// average; a pixel's list may be longer). Without it, [`LensMaskBudget::DEFAULT`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, ExtractComponent)]
pub struct LensMaskBudget(pub u32);

impl LensMaskBudget {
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
        let reports = LensMaskReports::default();
        app.add_plugins(ExtractComponentPlugin::<LensMaskBudget>::default())
            .insert_resource(reports.clone())
            .add_systems(PreUpdate, publish_lens_mask_readouts);
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app
            .insert_resource(reports)
            .init_resource::<SpecializedRenderPipelines<LensMaskPipelines>>()
            .add_systems(RenderStartup, init_lens_mask_pipelines.after(init_impostor_pipeline))
            .add_systems(
                Render,
                (
                    prepare_lens_masks.in_set(RenderSystems::PrepareResources),
                    read_lens_mask_stats.in_set(RenderSystems::Cleanup),
                ),
            )
            .add_systems(Core3d, lens_mask_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// The latest [`LensMaskStats`] of each lens-mask camera (main-world entity), shared by both
/// worlds; [`publish_lens_mask_readouts`] puts them on the cameras.
#[derive(Resource, Clone, Default)]
pub struct LensMaskReports(Arc<Mutex<Vec<(Entity, LensMaskStats)>>>);

impl LensMaskReports {
    fn publish(&self, camera: Entity, stats: LensMaskStats) {
        let mut reports = self.0.lock().unwrap_or_else(|e| e.into_inner());
        reports.retain(|(c, _)| *c != camera);
        reports.push((camera, stats));
    }
}

/// On a lens-mask camera: what its last read-back frame counted (the window shows it).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct LensMaskReadout(pub LensMaskStats);

pub fn publish_lens_mask_readouts(
    mut commands: Commands,
    reports: Res<LensMaskReports>,
    cameras: Query<(Entity, Option<&LensMaskReadout>)>,
) {
    let reports = std::mem::take(&mut *reports.0.lock().unwrap_or_else(|e| e.into_inner()));
    for (camera, stats) in reports {
        if let Ok((entity, current)) = cameras.get(camera)
            && current != Some(&LensMaskReadout(stats))
        {
            commands.entity(entity).insert(LensMaskReadout(stats));
        }
    }
}

/// What the last frame of a lens-mask view counted (`counters` in the shaders, after the
/// pool's node counter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LensMaskStats {
    /// Pixels that lost fragments to a full pool while samples were still open.
    pub degraded_pixels: u32,
    /// Fragments that found the pool spent (resolved as scalar coverage).
    pub lost_fragments: u32,
    /// Fragments in the pixels' lists, all together.
    pub fragments: u32,
    /// The longest list of a pixel.
    pub longest_list: u32,
}

/// The counters buffer's size.
const COUNTER_BYTES: u64 = size_of::<GpuLensMaskCounters>() as u64;

impl From<GpuLensMaskCounters> for LensMaskStats {
    fn from(c: GpuLensMaskCounters) -> Self {
        LensMaskStats {
            degraded_pixels: c.degraded_pixels,
            lost_fragments: c.lost_fragments,
            fragments: c.fragments,
            longest_list: c.longest_list,
        }
    }
}

#[derive(Resource)]
pub struct LensMaskPipelines {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
    mask_layout: BindGroupLayoutDescriptor,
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

/// The occluders' depth buffer (reverse-Z, as the view's).
const OCCLUDER_DEPTH_FORMAT: TextureFormat = TextureFormat::Depth32Float;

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
    type Key = LensMaskStage;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let layout = vec![self.view_layout.clone(), self.atoms_layout.clone(), self.mask_layout.clone()];
        let shader_defs = shared_shader_defs();
        match key {
            LensMaskStage::Occluders => RenderPipelineDescriptor {
                label: Some("lens_mask_occluders".into()),
                layout,
                vertex: VertexState {
                    shader: LENS_MASK_SHADER,
                    shader_defs: shader_defs.clone(),
                    entry_point: Some("vs_occluder".into()),
                    ..default()
                },
                primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
                depth_stencil: Some(occluder_depth(true)),
                fragment: Some(FragmentState {
                    shader: LENS_MASK_SHADER,
                    shader_defs,
                    entry_point: Some("fs_occluder".into()),
                    targets: vec![],
                }),
                ..default()
            },
            LensMaskStage::Build(format) => RenderPipelineDescriptor {
                label: Some("lens_mask_build".into()),
                layout: [layout, vec![self.order_layout.clone()]].concat(),
                vertex: VertexState {
                    shader: LENS_MASK_SHADER,
                    shader_defs: shader_defs.clone(),
                    entry_point: Some("vs_main".into()),
                    ..default()
                },
                primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
                depth_stencil: Some(occluder_depth(false)),
                fragment: Some(FragmentState {
                    shader: LENS_MASK_SHADER,
                    shader_defs: [
                        shader_defs,
                        self.early_depth_test.then(|| "EARLY_DEPTH_TEST".into()).into_iter().collect(),
                    ]
                    .concat(),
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
                    shader: LENS_MASK_RESOLVE_SHADER,
                    shader_defs,
                    entry_point: Some("fs_resolve".into()),
                    targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::ALL })],
                }),
                ..default()
            },
        }
    }
}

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

/// The node pool of a view: how many nodes, and the rows of a band that fills it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Pool {
    capacity: u32,
    band_rows: u32,
}

/// `lost` in the shaders: three colour sums and a sample count.
const LOST_BYTES_PER_PIXEL: u64 = 16;

/// Mask words per fragment for `samples` lens samples.
fn mask_words(samples: u32) -> u32 {
    samples.div_ceil(32)
}

fn pool_for(size: UVec2, samples: u32, budget: u32, max_binding: u64) -> Pool {
    let words = mask_words(samples) as u64;
    let node_bytes = 8 + 4 * words;
    let wanted = size.x as u64 * size.y as u64 * budget.max(1) as u64;
    // Links are 8 bytes a node, masks 4 a word: the larger binding limits the pool.
    let capacity = wanted.min(max_binding / 8.max(4 * words)).min(POOL_BYTES / node_bytes).min(u32::MAX as u64 - 1);
    // Rows whose budget fits the pool, and whose per-pixel buffers (`lost`, 16 bytes a pixel)
    // fit a binding; at least one.
    let band_rows = (capacity / (size.x as u64 * budget.max(1) as u64))
        .min(max_binding / (size.x as u64 * LOST_BYTES_PER_PIXEL))
        .clamp(1, size.y as u64);
    Pool { capacity: capacity.max(1) as u32, band_rows: band_rows as u32 }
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
    occluder_pipeline: CachedRenderPipelineId,
    build_pipeline: CachedRenderPipelineId,
    resolve_pipeline: CachedRenderPipelineId,
}

// The states of `LensMask::readback`: the buffer is free, holds a frame's counters, is being
// mapped, or is mapped. Counters are copied only into a free buffer, never into a mapped one.
const READBACK_IDLE: u8 = 0;
const READBACK_COPIED: u8 = 1;
const READBACK_MAPPING: u8 = 2;
const READBACK_MAPPED: u8 = 3;

impl LensMask {
    /// Starts mapping the counters of the frame just submitted, if a copy was made.
    pub(super) fn request_stats(&self) {
        if self
            .readback
            .compare_exchange(READBACK_COPIED, READBACK_MAPPING, Ordering::AcqRel, Ordering::Acquire)
            .is_ok()
        {
            let state = self.readback.clone();
            self.stats_readback.slice(..).map_async(MapMode::Read, move |result| {
                // A failed map (device lost) leaves the view without statistics, never stuck.
                state.store(if result.is_ok() { READBACK_MAPPED } else { READBACK_IDLE }, Ordering::Release);
            });
        }
    }

    /// The counters, once mapped; grows the pool of a view without a set budget that lost
    /// fragments, and publishes them for the camera.
    pub(super) fn take_stats(&self, reports: &LensMaskReports, camera: &MainEntity) -> Option<LensMaskStats> {
        if self.readback.load(Ordering::Acquire) != READBACK_MAPPED {
            return None;
        }
        let data = self.stats_readback.slice(..).get_mapped_range();
        let stats = LensMaskStats::from(bytemuck::pod_read_unaligned::<GpuLensMaskCounters>(&data));
        drop(data);
        self.stats_readback.unmap();
        self.readback.store(READBACK_IDLE, Ordering::Release);
        if stats.lost_fragments > 0 && !self.budget_set {
            let grown = self.grown_budget.load(Ordering::Relaxed);
            self.grown_budget.store((grown * 2).min(LensMaskBudget::MAX_GROWN), Ordering::Relaxed);
        }
        reports.publish(camera.id(), stats);
        Some(stats)
    }
}

/// On a lens-mask view whose counters are read back in the frame that drew them (a captured
/// view, render/capture.rs): the readout below, a frame late, leaves them alone.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct StatsReadInFrame;

/// Reads back the counters of views no capture waits for, a frame or more late.
pub fn read_lens_mask_stats(
    views: Query<(&LensMask, &MainEntity), Without<StatsReadInFrame>>,
    reports: Res<LensMaskReports>,
) {
    for (mask, camera) in &views {
        mask.take_stats(&reports, camera);
        mask.request_stats();
    }
}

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

pub fn prepare_lens_masks(
    mut commands: Commands,
    views: Query<LensMaskView>,
    pipelines: Res<LensMaskPipelines>,
    mut specialized: ResMut<SpecializedRenderPipelines<LensMaskPipelines>>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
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
        let occluder_pipeline = specialized.specialize(&pipeline_cache, &pipelines, LensMaskStage::Occluders);
        let build_pipeline = specialized.specialize(&pipeline_cache, &pipelines, LensMaskStage::Build(format));
        let resolve_pipeline = specialized.specialize(&pipeline_cache, &pipelines, LensMaskStage::Resolve(format));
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
                (mask.occluder_pipeline, mask.build_pipeline, mask.resolve_pipeline) =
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
                (mask.occluder_pipeline, mask.build_pipeline, mask.resolve_pipeline) =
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
        .create_texture(&TextureDescriptor {
            label: Some("lens_mask_occluders"),
            size: Extent3d { width: size.x, height: size.y, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: TextureDimension::D2,
            format: OCCLUDER_DEPTH_FORMAT,
            usage: TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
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
        occluder_pipeline: CachedRenderPipelineId::INVALID,
        build_pipeline: CachedRenderPipelineId::INVALID,
        resolve_pipeline: CachedRenderPipelineId::INVALID,
    }
}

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
    let (Some(occluder), Some(build), Some(resolve), Some(order)) = (
        pipeline_cache.get_render_pipeline(mask.occluder_pipeline),
        pipeline_cache.get_render_pipeline(mask.build_pipeline),
        pipeline_cache.get_render_pipeline(mask.resolve_pipeline),
        orders.for_view(view_entity, atoms.count),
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
        if atoms.count > 0 {
            pass.set_pipeline(occluder);
            pass.set_bind_group(0, view_bind_group, &[atom_view.uniform_offset]);
            pass.set_bind_group(1, &atoms.bind_group, &[]);
            pass.set_bind_group(2, &mask.group, &[0]);
            pass.draw(0..4, 0..atoms.count);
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
        if atoms.count > 0 {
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
            pass.draw(0..4, 0..atoms.count);
        }
        let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
            label: Some("lens_mask_resolve"),
            color_attachments: &[Some(target.get_color_attachment())],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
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
    draw.drawn(view_entity, atoms.count);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_fits_the_limits_and_bands_share_it() {
        let hd = UVec2::new(1280, 720);
        let limit = 128 << 20;
        // 64 samples: 16 bytes a node; the whole view fits.
        assert_eq!(pool_for(hd, 64, 16, limit), Pool { capacity: 1280 * 720 * 16, band_rows: 720 });
        // The links' binding limit (16 Mi nodes of 8 bytes) bounds the pool: bands.
        assert_eq!(pool_for(hd, 64, 24, limit), Pool { capacity: 16 << 20, band_rows: (16 << 20) / (1280 * 24) });
        let uhd = pool_for(UVec2::new(3840, 2160), 64, 16, limit);
        assert_eq!(uhd, Pool { capacity: 16 << 20, band_rows: (16 << 20) / (3840 * 16) });
        // 256 samples: the masks' limit (32 bytes a node) bounds it.
        assert_eq!(pool_for(hd, 256, 16, limit).capacity, 4 << 20);
        // The per-pixel buffers of a band fit a binding too (16 bytes a pixel).
        assert_eq!(pool_for(UVec2::new(16384, 16384), 64, 1, limit).band_rows, 512);
        // Never an empty band, whatever the view.
        assert_eq!(pool_for(UVec2::new(16384, 16384), 256, 4096, limit).band_rows, 1);
    }
}
