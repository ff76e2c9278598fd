//! Atom data on the GPU: two storage buffers (spheres, colours) filled from the atom
//! entities. Extraction copies only what [`AtomRevision`] says changed, and nothing at all
//! while the scene stands still; the render world keeps no CPU copy after the upload.

use super::gpu_types::{GpuAtomSphere, pack_srgb8};
use crate::scene::{AtomColor, AtomIndex, AtomPosition, AtomRadius, AtomRevision};
use bevy::prelude::*;
use bevy::render::Extract;
use bevy::render::render_resource::{
    BindGroup, BindGroupEntries, BindGroupLayoutDescriptor, Buffer, BufferDescriptor, BufferUsages, PipelineCache,
};
use bevy::render::renderer::{RenderDevice, RenderQueue};

/// What changed since the last extraction, in atom-index order.
#[derive(Resource, Default)]
pub struct ExtractedAtoms {
    count: u32,
    spheres: Option<Vec<GpuAtomSphere>>,
    colors: Option<Vec<u32>>,
    revision: AtomRevision,
}

/// The atom buffers and their bind group (group 1 of the atom pipelines).
#[derive(Resource)]
pub struct GpuAtoms {
    pub spheres: Buffer,
    pub colors: Buffer,
    pub count: u32,
    capacity: u32,
    pub bind_group: BindGroup,
    /// The main-world revision these buffers show.
    pub revision: AtomRevision,
}

/// Layout of [`GpuAtoms::bind_group`]; created in `RenderStartup`.
#[derive(Resource)]
pub struct AtomBindGroupLayout(pub BindGroupLayoutDescriptor);

pub fn extract_atoms(
    mut commands: Commands,
    revision: Extract<Res<AtomRevision>>,
    atoms: Extract<Query<(&AtomIndex, &AtomPosition, &AtomRadius, &AtomColor)>>,
    mut seen: Local<Option<(AtomRevision, usize)>>,
) {
    let revision = **revision;
    let count = atoms.iter().len();
    if *seen == Some((revision, count)) {
        return;
    }
    // A new atom count means new buffers, which need both halves.
    let previous = seen.filter(|&(_, n)| n == count).map(|(r, _)| r);
    let geometry_changed = previous.is_none_or(|p| p.geometry != revision.geometry);
    let colors_changed = previous.is_none_or(|p| p.colors != revision.colors);
    let mut spheres = geometry_changed.then(|| vec![GpuAtomSphere::ZERO; count]);
    let mut colors = colors_changed.then(|| vec![0u32; count]);
    for (index, position, radius, color) in &atoms {
        let i = index.0 as usize;
        if let Some(s) = spheres.as_mut().and_then(|s| s.get_mut(i)) {
            *s = position.0.extend(radius.0);
        }
        if let Some(c) = colors.as_mut().and_then(|c| c.get_mut(i)) {
            *c = pack_srgb8(color.0);
        }
    }
    *seen = Some((revision, count));
    commands.insert_resource(ExtractedAtoms { count: count as u32, spheres, colors, revision });
}

pub fn prepare_atom_buffers(
    mut commands: Commands,
    extracted: Option<ResMut<ExtractedAtoms>>,
    gpu: Option<ResMut<GpuAtoms>>,
    layout: Res<AtomBindGroupLayout>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    let Some(mut extracted) = extracted else { return };
    let extracted = std::mem::take(&mut *extracted);
    commands.remove_resource::<ExtractedAtoms>();
    match gpu {
        Some(mut gpu) if gpu.capacity >= extracted.count => write(&mut gpu, extracted, &queue),
        _ => {
            let mut fresh = allocate(&device, &pipeline_cache, &layout.0, extracted.count);
            write(&mut fresh, extracted, &queue);
            commands.insert_resource(fresh);
        }
    }
}

fn write(gpu: &mut GpuAtoms, extracted: ExtractedAtoms, queue: &RenderQueue) {
    if let Some(spheres) = &extracted.spheres {
        queue.write_buffer(&gpu.spheres, 0, bytemuck::cast_slice(spheres));
    }
    if let Some(colors) = &extracted.colors {
        queue.write_buffer(&gpu.colors, 0, bytemuck::cast_slice(colors));
    }
    gpu.count = extracted.count;
    gpu.revision = extracted.revision;
}

fn allocate(
    device: &RenderDevice,
    pipeline_cache: &PipelineCache,
    layout: &BindGroupLayoutDescriptor,
    count: u32,
) -> GpuAtoms {
    // A zero-sized binding is invalid; keep room for one atom.
    let capacity = count.max(1);
    let buffer = |label, stride: u64| {
        device.create_buffer(&BufferDescriptor {
            label: Some(label),
            size: stride * capacity as u64,
            usage: BufferUsages::STORAGE | BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    };
    let spheres = buffer("atom_spheres", size_of::<GpuAtomSphere>() as u64);
    let colors = buffer("atom_colors", size_of::<u32>() as u64);
    let bind_group = device.create_bind_group(
        "atom_bind_group",
        &pipeline_cache.get_bind_group_layout(layout),
        &BindGroupEntries::sequential((spheres.as_entire_binding(), colors.as_entire_binding())),
    );
    GpuAtoms { spheres, colors, count: 0, capacity, bind_group, revision: AtomRevision::default() }
}
