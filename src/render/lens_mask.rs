//! Exact lens-sample depth of field from the enlarged impostors (shaders/lens_mask.wgsl): per
//! pixel and lens sample, the nearest sphere hit along that sample's ray wins, as in the
//! accumulation reference with the same samples, but from two passes of the atoms per chunk of
//! samples instead of one sharp render per sample. Order-independent (atomics on the nearest
//! depth), so no sorting and no per-pixel fragment lists: memory is one word per pixel and
//! sample of a chunk, and the chunk is sized so that the buffer fits the device's storage
//! binding limit.

use super::atoms::GpuAtoms;
use super::dof::{DepthOfFieldSettings, DofMode};
use super::gpu_types::GpuMaskParams;
use super::impostor::{DrawReport, ImpostorPipeline, ImpostorView, ImpostorViewUniforms};
use super::shaders::{LENS_MASK_COMPOSITE_SHADER, LENS_MASK_SHADER};
use crate::optics::fibonacci_disc;
use bevy::core_pipeline::FullscreenShader;
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_resource::binding_types::{
    storage_buffer_read_only_sized, storage_buffer_sized, uniform_buffer,
};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, RenderQueue, ViewQuery};
use bevy::render::view::ViewTarget;

/// The most lens samples the mode takes.
pub const MAX_LENS_MASK_SAMPLES: u32 = 1024;
/// Uniform offsets are aligned to this.
const PARAMS_STRIDE: u64 = 256;

#[derive(Resource)]
pub struct LensMaskPipelines {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
    mask_layout: BindGroupLayoutDescriptor,
    composite_layout: BindGroupLayoutDescriptor,
    fullscreen: FullscreenShader,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum LensMaskStage {
    Nearest(TextureFormat),
    Accumulate(TextureFormat),
    Composite(TextureFormat),
}

impl SpecializedRenderPipeline for LensMaskPipelines {
    type Key = LensMaskStage;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let (entry, format) = match key {
            LensMaskStage::Nearest(f) => ("fs_nearest", f),
            LensMaskStage::Accumulate(f) => ("fs_accumulate", f),
            LensMaskStage::Composite(f) => ("fs_composite", f),
        };
        if let LensMaskStage::Composite(_) = key {
            return RenderPipelineDescriptor {
                label: Some("lens_mask_composite".into()),
                layout: vec![self.composite_layout.clone()],
                vertex: self.fullscreen.to_vertex_state(),
                fragment: Some(FragmentState {
                    shader: LENS_MASK_COMPOSITE_SHADER,
                    entry_point: Some(entry.into()),
                    targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::ALL })],
                    ..default()
                }),
                ..default()
            };
        }
        RenderPipelineDescriptor {
            label: Some(format!("lens_mask_{entry}").into()),
            layout: vec![self.view_layout.clone(), self.atoms_layout.clone(), self.mask_layout.clone()],
            vertex: VertexState { shader: LENS_MASK_SHADER, entry_point: Some("vs_main".into()), ..default() },
            primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
            fragment: Some(FragmentState {
                shader: LENS_MASK_SHADER,
                entry_point: Some(entry.into()),
                // The fragments write storage buffers only.
                targets: vec![Some(ColorTargetState { format, blend: None, write_mask: ColorWrites::empty() })],
                ..default()
            }),
            ..default()
        }
    }
}

pub fn init_lens_mask_pipelines(
    mut commands: Commands,
    impostor: Res<ImpostorPipeline>,
    fullscreen: Res<FullscreenShader>,
) {
    let mask_layout = BindGroupLayoutDescriptor::new(
        "lens_mask_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::VERTEX_FRAGMENT,
            (
                uniform_buffer::<GpuMaskParams>(true),
                storage_buffer_read_only_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_sized(false, None),
                storage_buffer_read_only_sized(false, None),
            ),
        ),
    );
    let composite_layout = BindGroupLayoutDescriptor::new(
        "lens_mask_composite_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::FRAGMENT,
            (uniform_buffer::<GpuMaskParams>(false), storage_buffer_read_only_sized(false, None)),
        ),
    );
    let (view_layout, atoms_layout) = impostor.layouts();
    commands.insert_resource(LensMaskPipelines {
        view_layout,
        atoms_layout,
        mask_layout,
        composite_layout,
        fullscreen: fullscreen.clone(),
    });
}

/// A view's lens-mask buffers and pipelines.
#[derive(Component)]
pub struct LensMask {
    size: UVec2,
    samples: u32,
    chunk: u32,
    nearest: Buffer,
    sums: Buffer,
    params: Buffer,
    group: BindGroup,
    composite_group: BindGroup,
    nearest_pipeline: CachedRenderPipelineId,
    accumulate_pipeline: CachedRenderPipelineId,
    composite_pipeline: CachedRenderPipelineId,
}

impl LensMask {
    fn chunks(&self) -> u32 {
        self.samples.div_ceil(self.chunk)
    }
}

/// Samples per chunk: as many as the storage binding limit allows for this view.
fn chunk_size(samples: u32, size: UVec2, max_binding: u64) -> u32 {
    let per_sample = 4 * size.x as u64 * size.y as u64;
    (max_binding / per_sample.max(1)).clamp(1, samples as u64) as u32
}

#[allow(clippy::too_many_arguments)]
pub fn prepare_lens_masks(
    mut commands: Commands,
    views: Query<(Entity, &ExtractedCamera, &ViewTarget, Option<&DepthOfFieldSettings>, Option<&LensMask>)>,
    pipelines: Res<LensMaskPipelines>,
    mut specialized: ResMut<SpecializedRenderPipelines<LensMaskPipelines>>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    for (entity, camera, target, dof, existing) in &views {
        let Some(dof) = dof.filter(|d| d.mode == DofMode::LensMask) else {
            if existing.is_some() {
                commands.entity(entity).remove::<LensMask>();
            }
            continue;
        };
        let Some(size) = camera.physical_viewport_size.filter(|s| s.x > 0 && s.y > 0) else { continue };
        let samples = dof.samples.clamp(1, MAX_LENS_MASK_SAMPLES);
        let background = super::camera::extracted_background(camera);
        let format = target.main_texture_format();
        let mut specialize = |stage| specialized.specialize(&pipeline_cache, &pipelines, stage);
        let ids = (
            specialize(LensMaskStage::Nearest(format)),
            specialize(LensMaskStage::Accumulate(format)),
            specialize(LensMaskStage::Composite(format)),
        );
        let reuse = existing.filter(|m| m.size == size && m.samples == samples);
        let mask = match reuse {
            Some(m) => LensMask {
                nearest_pipeline: ids.0,
                accumulate_pipeline: ids.1,
                composite_pipeline: ids.2,
                size: m.size,
                samples: m.samples,
                chunk: m.chunk,
                nearest: m.nearest.clone(),
                sums: m.sums.clone(),
                params: m.params.clone(),
                group: m.group.clone(),
                composite_group: m.composite_group.clone(),
            },
            None => allocate(&device, &queue, &pipeline_cache, &pipelines, size, samples, ids),
        };
        let params: Vec<u8> = (0..mask.chunks())
            .flat_map(|c| {
                let start = c * mask.chunk;
                let p = GpuMaskParams {
                    width: size.x,
                    chunk_start: start,
                    chunk_len: mask.chunk.min(samples - start),
                    total: samples,
                    background: background.to_vec4(),
                };
                let mut bytes = bytemuck::bytes_of(&p).to_vec();
                bytes.resize(PARAMS_STRIDE as usize, 0);
                bytes
            })
            .collect();
        queue.write_buffer(&mask.params, 0, &params);
        commands.entity(entity).insert(mask);
    }
}

fn allocate(
    device: &RenderDevice,
    queue: &RenderQueue,
    pipeline_cache: &PipelineCache,
    pipelines: &LensMaskPipelines,
    size: UVec2,
    samples: u32,
    (nearest_pipeline, accumulate_pipeline, composite_pipeline): (
        CachedRenderPipelineId,
        CachedRenderPipelineId,
        CachedRenderPipelineId,
    ),
) -> LensMask {
    let max_binding = device.limits().max_storage_buffer_binding_size;
    let chunk = chunk_size(samples, size, max_binding);
    let pixels = size.x as u64 * size.y as u64;
    let buffer = |label, bytes: u64, usage| {
        device.create_buffer(&BufferDescriptor { label: Some(label), size: bytes, usage, mapped_at_creation: false })
    };
    let storage = BufferUsages::STORAGE | BufferUsages::COPY_DST;
    let nearest = buffer("lens_mask_nearest", pixels * chunk as u64 * 4, storage);
    let sums = buffer("lens_mask_sums", pixels * 16, storage);
    let chunks = samples.div_ceil(chunk) as u64;
    let params = buffer("lens_mask_params", chunks * PARAMS_STRIDE, BufferUsages::UNIFORM | BufferUsages::COPY_DST);
    // The reference's lens points, sorted into the shader's grid.
    let (pattern, cell_starts) = lens_grid(&fibonacci_disc(samples as usize));
    let pattern_buffer = buffer("lens_mask_pattern", (pattern.len() * 8) as u64, storage);
    queue.write_buffer(&pattern_buffer, 0, bytemuck::cast_slice(&pattern));
    let cells_buffer = buffer("lens_mask_cells", (cell_starts.len() * 4) as u64, storage);
    queue.write_buffer(&cells_buffer, 0, bytemuck::cast_slice(&cell_starts));
    let params_binding = BufferBinding {
        buffer: &params,
        offset: 0,
        size: std::num::NonZeroU64::new(std::mem::size_of::<GpuMaskParams>() as u64),
    };
    let group = device.create_bind_group(
        "lens_mask_bind_group",
        &pipeline_cache.get_bind_group_layout(&pipelines.mask_layout),
        &BindGroupEntries::sequential((
            BindingResource::Buffer(params_binding.clone()),
            pattern_buffer.as_entire_binding(),
            nearest.as_entire_binding(),
            sums.as_entire_binding(),
            cells_buffer.as_entire_binding(),
        )),
    );
    let composite_group = device.create_bind_group(
        "lens_mask_composite_bind_group",
        &pipeline_cache.get_bind_group_layout(&pipelines.composite_layout),
        &BindGroupEntries::sequential((BindingResource::Buffer(params_binding), sums.as_entire_binding())),
    );
    LensMask {
        size,
        samples,
        chunk,
        nearest,
        sums,
        params,
        group,
        composite_group,
        nearest_pipeline,
        accumulate_pipeline,
        composite_pipeline,
    }
}

/// `LENS_GRID` in shaders/lens_mask.wgsl.
const LENS_GRID: usize = 16;

/// The lens points sorted by the grid cell over [-1, 1]^2 they fall in (row by row), and where
/// each cell's points start (one entry more than cells).
fn lens_grid(points: &[Vec2]) -> (Vec<[f32; 2]>, Vec<u32>) {
    let cell = |p: &Vec2| {
        let c =
            ((*p + Vec2::ONE) * 0.5 * LENS_GRID as f32).floor().clamp(Vec2::ZERO, Vec2::splat(LENS_GRID as f32 - 1.0));
        c.y as usize * LENS_GRID + c.x as usize
    };
    let mut sorted: Vec<&Vec2> = points.iter().collect();
    sorted.sort_by_key(|p| cell(p));
    let mut starts = vec![0u32; LENS_GRID * LENS_GRID + 1];
    for p in &sorted {
        starts[cell(p) + 1] += 1;
    }
    for i in 1..starts.len() {
        starts[i] += starts[i - 1];
    }
    (sorted.iter().map(|p| p.to_array()).collect(), starts)
}

#[allow(clippy::too_many_arguments)]
pub fn lens_mask_pass(
    view: ViewQuery<(&ViewTarget, &ImpostorView, &LensMask)>,
    atoms: Option<Res<GpuAtoms>>,
    uniforms: Res<ImpostorViewUniforms>,
    pipeline_cache: Res<PipelineCache>,
    report: DrawReport,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, impostor, mask) = view.into_inner();
    let (Some(atoms), Some(view_bind_group)) = (atoms, uniforms.bind_group.as_ref()) else { return };
    let (Some(nearest), Some(accumulate), Some(composite)) = (
        pipeline_cache.get_render_pipeline(mask.nearest_pipeline),
        pipeline_cache.get_render_pipeline(mask.accumulate_pipeline),
        pipeline_cache.get_render_pipeline(mask.composite_pipeline),
    ) else {
        return;
    };
    let encoder = ctx.command_encoder();
    encoder.clear_buffer(&mask.sums, 0, None);
    for chunk in 0..mask.chunks() {
        encoder.clear_buffer(&mask.nearest, 0, None);
        for (label, pipeline) in [("lens_mask_nearest", nearest), ("lens_mask_accumulate", accumulate)] {
            let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
                label: Some(label),
                color_attachments: &[Some(RenderPassColorAttachment {
                    view: target.main_texture_view(),
                    depth_slice: None,
                    resolve_target: None,
                    ops: Operations { load: LoadOp::Load, store: StoreOp::Store },
                })],
                ..default()
            });
            if atoms.count > 0 {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, view_bind_group, &[impostor.uniform_offset]);
                pass.set_bind_group(1, &atoms.bind_group, &[]);
                pass.set_bind_group(2, &mask.group, &[chunk * PARAMS_STRIDE as u32]);
                pass.draw(0..4, 0..atoms.count);
            }
        }
    }
    let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
        label: Some("lens_mask_composite"),
        color_attachments: &[Some(target.get_color_attachment())],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_render_pipeline(composite);
    pass.set_bind_group(0, &mask.composite_group, &[]);
    pass.draw(0..3, 0..1);
    report.drawn(view_entity, atoms.count);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_fit_the_binding_limit() {
        let size = UVec2::new(1280, 720);
        assert_eq!(chunk_size(64, size, 128 << 20), 36);
        assert_eq!(chunk_size(16, size, 128 << 20), 16);
        assert_eq!(chunk_size(64, UVec2::new(8000, 8000), 128 << 20), 1, "at least one sample a chunk");
    }

    #[test]
    fn the_lens_grid_keeps_every_point_and_indexes_its_cells() {
        let points = fibonacci_disc(64);
        let (sorted, starts) = lens_grid(&points);
        let cells = LENS_GRID * LENS_GRID;
        assert_eq!((sorted.len(), starts.len(), *starts.last().unwrap()), (64, cells + 1, 64));
        for cell in 0..cells {
            for p in &sorted[starts[cell] as usize..starts[cell + 1] as usize] {
                let c = ((Vec2::from(*p) + Vec2::ONE) * 0.5 * LENS_GRID as f32).floor();
                assert_eq!(c.y as usize * LENS_GRID + c.x as usize, cell);
            }
        }
        let mut a: Vec<[u32; 2]> = points.iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect();
        let mut b: Vec<[u32; 2]> = sorted.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
        a.sort();
        b.sort();
        assert_eq!(a, b, "the same lens points as the reference");
    }
}
