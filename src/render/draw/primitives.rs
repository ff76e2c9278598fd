//! The primitives on the GPU: two storage buffers filled from the atom entities, [`DrawnBonds`]
//! and the [`CartoonShape`]: the primitives, kind after kind as [`PrimitiveLayout`] lays them
//! out ([`scene_layout`]: the spheres, each atom's then each cartoon node's; the cylinders, each
//! drawn bond's then the cartoon tube's; the cartoon's ribbon segments; the surfaces' records,
//! with their headers after every primitive), so that an instance
//! index or an entry names any, and the spheres' colours with their occlusion. Extraction copies only what [`AtomRevision`] says changed, and nothing at
//! all while the scene stands still; the render world keeps no CPU copy of the atoms. Bonds
//! read their atoms' buffers, so a trajectory frame moves them without touching theirs.

use crate::occlusion::Occlusion;
use crate::primitive::segment::GpuSegment;
use crate::primitive::sphere::GpuSphere;
use crate::primitive::surface::{GpuSurfaceHeader, GpuSurfaceRecord, HEADER_RECORDS, NEAR, WHOLE};
use crate::primitive::{Kind, KindSet, PrimitiveLayout};
use crate::render::draw::surface_atlas::SurfaceAtlas;
use crate::render::gpu_types::{GpuAtomLook, JOINT_ALPHA, SURFACE_ALPHA, pack_srgb8};
use crate::scene::{
    AtomColor, AtomIndex, AtomOcclusion, AtomPosition, AtomRadius, AtomRevision, CartoonShape, DrawnBonds, SurfaceShape,
};
use bevy::prelude::*;
use bevy::render::Extract;
use bevy::render::render_resource::{
    BindGroup, BindGroupEntries, BindGroupLayoutDescriptor, Buffer, BufferDescriptor, BufferUsages, PipelineCache,
};
use bevy::render::renderer::{RenderDevice, RenderQueue};

/// The primitive buffers (every drawn sphere and bond) and their bind group (group 1 of the
/// primitive pipelines).
#[derive(Resource)]
pub struct GpuPrimitives {
    /// `primitives`: [`GpuSphere`] per atom and per cartoon node, then [`GpuSegment`] per
    /// cylinder and per ribbon segment.
    pub primitives: Buffer,
    /// `atom_looks`: [`GpuAtomLook`] per atom and per cartoon node.
    pub looks: Buffer,
    /// Whether any atom or node is occluded: the passes then shade even flat atoms by their
    /// normals.
    pub occluded: bool,
    /// Whether any atom is, and whether any node is.
    occluded_parts: [bool; 2],
    /// Where each kind lies in `primitives`.
    pub layout: PrimitiveLayout,
    /// Records the buffer holds (the primitives, then the surfaces' headers).
    capacity: u32,
    /// The surfaces' grids.
    atlas: SurfaceAtlas,
    /// Group 1 of every atom pass: both buffers and the atlas.
    pub bind_group: BindGroup,
    /// The main-world revision these buffers show.
    pub revision: AtomRevision,
}

impl GpuPrimitives {
    /// The primitives in the buffers.
    pub fn primitive_count(&self) -> u32 {
        self.layout.total()
    }

    /// The primitives a view draws (its draw order lists): with outlines each one's halo too,
    /// numbered after them (`GpuOutline::first`).
    pub fn drawn_count(&self, outlined: bool) -> u32 {
        self.primitive_count() * (1 + outlined as u32)
    }

    /// The kinds the scene has.
    pub fn kinds(&self) -> KindSet {
        self.layout.kinds()
    }
}

/// The kinds the passes make pipelines for: the scene's, or before anything is extracted (or
/// with nothing drawn) the first registered kind's, so that a view's pipelines are ready.
pub fn scene_kinds(atoms: Option<&GpuPrimitives>) -> KindSet {
    let kinds = atoms.map_or(KindSet::default(), GpuPrimitives::kinds);
    if kinds.is_empty() { KindSet::only(Kind::ALL[0]) } else { kinds }
}

/// The two spheres of each of the scene's segments, in the buffer's order (`scene_layout`): the
/// cylinders (the drawn bonds, then the cartoon's tube), then the ribbon segments.
pub fn segment_ends<'a>(bonds: &'a DrawnBonds, cartoon: &'a CartoonShape) -> impl Iterator<Item = [u32; 2]> + 'a {
    let cylinders = bonds.0.iter().chain(&cartoon.tube).map(|b| b.atoms);
    cylinders.chain(cartoon.ribbons.iter().map(|r| r.nodes))
}

/// The scene's primitives, kind by kind.
pub fn scene_layout(
    atom_count: usize,
    bonds: &DrawnBonds,
    cartoon: &CartoonShape,
    surfaces: &SurfaceShape,
) -> PrimitiveLayout {
    let mut layout = PrimitiveLayout::default();
    layout.counts[Kind::Sphere as usize] = (atom_count + cartoon.cartoon.nodes.len()) as u32;
    layout.counts[Kind::Cylinder as usize] = (bonds.0.len() + cartoon.tube.len()) as u32;
    layout.counts[Kind::Ribbon as usize] = cartoon.ribbons.len() as u32;
    layout.counts[Kind::Surface as usize] = surfaces.record_count() as u32;
    layout
}

/// The view depth the draw order sorts each of the surfaces' records at, in the buffer's order
/// (each surface's near and far whole records, then its tiles), from the eye, its forward axis
/// and the focal plane's depth: a tile's centre; the near record in front of the focal plane
/// and the grid's centre, the far one behind both, so that what lies at the focal plane
/// composites between them.
pub fn surface_record_depths(
    surfaces: &SurfaceShape,
    eye: Vec3,
    forward: Vec3,
    focus: f32,
) -> impl Iterator<Item = f32> + '_ {
    surfaces.surfaces.iter().flat_map(move |s| {
        let f = &s.field;
        let depth = move |c: Vec3| forward.dot(f.origin + f.spacing * c - eye);
        let last = Vec3::from(f.dims.map(|n| n as f32)) - 1.0;
        let half = crate::primitive::surface::TILE as f32 * 0.5;
        let centre = depth(last * 0.5);
        let tiles = s.tiles.iter().map(move |b| depth((Vec3::from(b.map(|c| c as f32)) + half).min(last)));
        [centre.min(focus) - 1.0e-3, centre.max(focus) + 1.0e-3].into_iter().chain(tiles)
    })
}

/// The surfaces' records and headers ([`crate::primitive::surface`]): each surface's whole
/// record then its tiles, and each header, at `headers` in the buffer.
fn surface_records(surfaces: &SurfaceShape, headers: u32) -> (Vec<GpuSurfaceRecord>, Vec<GpuSurfaceHeader>) {
    let mut records = Vec::with_capacity(surfaces.record_count());
    let mut out = Vec::with_capacity(surfaces.surfaces.len());
    for (k, (s, offset)) in surfaces.surfaces.iter().zip(&surfaces.atlas.offsets).enumerate() {
        let header = headers + HEADER_RECORDS * k as u32;
        records.push(GpuSurfaceRecord { cell: [0; 3], header: header | WHOLE | NEAR });
        records.push(GpuSurfaceRecord { cell: [0; 3], header: header | WHOLE });
        records.extend(s.tiles.iter().map(|&cell| GpuSurfaceRecord { cell, header }));
        out.push(GpuSurfaceHeader::new(&s.field, *offset, surfaces.occluded));
    }
    (records, out)
}

/// Layout of [`GpuPrimitives::bind_group`]; created in `RenderStartup`.
#[derive(Resource)]
pub struct PrimitiveBindGroupLayout(pub BindGroupLayoutDescriptor);

/// Copies what changed straight from the atom components into the queue's staging memory:
/// no intermediate vector, so a million atoms cost their 24 bytes of GPU data and nothing
/// more on the CPU side.
pub fn extract_primitives(
    mut commands: Commands,
    revision: Extract<Res<AtomRevision>>,
    atoms: Extract<Query<(&AtomIndex, &AtomPosition, &AtomRadius, &AtomColor, &AtomOcclusion)>>,
    bonds: Extract<Res<DrawnBonds>>,
    cartoon: Extract<Res<CartoonShape>>,
    surfaces: Extract<Res<SurfaceShape>>,
    gpu: Option<ResMut<GpuPrimitives>>,
    layout: Res<PrimitiveBindGroupLayout>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    let revision = **revision;
    let atom_count = atoms.iter().len() as u32;
    let scene = scene_layout(atom_count as usize, &bonds, &cartoon, &surfaces);
    let records = scene.total() + HEADER_RECORDS * surfaces.surfaces.len() as u32;
    let mut fresh = None;
    let gpu = match gpu {
        Some(gpu) if gpu.capacity >= records && gpu.atlas.fits(&surfaces) => {
            if gpu.revision == revision && gpu.layout == scene {
                return;
            }
            gpu.into_inner()
        }
        _ => fresh.insert(allocate(&device, &pipeline_cache, &layout.0, records, surfaces.atlas.dims)),
    };
    // New buffers (or new counts of any kind) need everything.
    let whole = gpu.layout != scene || gpu.revision == AtomRevision::default();
    // A trajectory frame rebuilds the cartoon: its segments are written again, the atoms'
    // bonds only when they changed.
    let cartoon_changed = whole || gpu.revision.cartoon != revision.cartoon;
    let cylinders = scene.first(Kind::Cylinder);
    if whole || gpu.revision.bonds != revision.bonds {
        write_segments(&queue, &gpu.primitives, cylinders, bonds.0.iter().map(GpuSegment::cylinder), bonds.0.len());
    }
    if cartoon_changed {
        let tube = cylinders + bonds.0.len() as u32;
        write_segments(
            &queue,
            &gpu.primitives,
            tube,
            cartoon.tube.iter().map(GpuSegment::cylinder),
            cartoon.tube.len(),
        );
        let ribbons = cartoon.ribbons.iter().map(GpuSegment::ribbon);
        write_segments(&queue, &gpu.primitives, scene.first(Kind::Ribbon), ribbons, cartoon.ribbons.len());
    }
    if whole || gpu.revision.surface != revision.surface {
        let (records, headers) = surface_records(&surfaces, scene.total());
        write_records(&queue, &gpu.primitives, scene.first(Kind::Surface), &records);
        write_records(&queue, &gpu.primitives, scene.total(), &headers);
        gpu.atlas.write_distances(&queue, &surfaces);
    }
    if whole || gpu.revision.surface_colors != revision.surface_colors {
        gpu.atlas.write_colors(&queue, &surfaces);
    }
    gpu.layout = scene;
    let write_geometry = whole || gpu.revision.geometry != revision.geometry;
    let write_looks = whole || gpu.revision.colors != revision.colors || gpu.revision.occlusion != revision.occlusion;
    // Staging memory for `length` elements of `stride` bytes from element `first`.
    let staging = |buffer: &Buffer, stride: usize, first: u32, length: usize, write: bool| {
        let size = std::num::NonZeroU64::new((stride * length) as u64).filter(|_| write)?;
        queue.write_buffer_with(buffer, stride as u64 * first as u64, size)
    };
    let (sphere_size, look_size) = (size_of::<GpuSphere>(), size_of::<GpuAtomLook>());
    let mut spheres = staging(&gpu.primitives, sphere_size, 0, atom_count as usize, write_geometry);
    let mut looks = staging(&gpu.looks, look_size, 0, atom_count as usize, write_looks);
    let unoccluded = Occlusion::NONE.pack_snorm8();
    if write_looks {
        gpu.occluded_parts[0] = false;
    }
    for (index, position, radius, color, occluded) in &atoms {
        let i = index.0 as usize;
        if let Some(view) = spheres.as_mut() {
            let sphere: GpuSphere = position.0.extend(radius.0);
            view.slice(16 * i..16 * i + 16).copy_from_slice(bytemuck::bytes_of(&sphere));
        }
        if let Some(view) = looks.as_mut() {
            let look = GpuAtomLook { color: pack_srgb8(color.0), occlusion: occluded.0 };
            view.slice(8 * i..8 * i + 8).copy_from_slice(bytemuck::bytes_of(&look));
            gpu.occluded_parts[0] |= occluded.0 != unoccluded;
        }
    }
    // The cartoon's few thousand nodes are written whole whenever anything of them changed.
    let nodes = &cartoon.cartoon.nodes;
    let write_nodes = cartoon_changed || write_looks;
    let mut node_spheres = staging(&gpu.primitives, sphere_size, atom_count, nodes.len(), write_nodes);
    let mut node_looks = staging(&gpu.looks, look_size, atom_count, nodes.len(), write_nodes);
    if let (Some(spheres), Some(looks)) = (node_spheres.as_mut(), node_looks.as_mut()) {
        gpu.occluded_parts[1] = false;
        for (k, node) in nodes.iter().enumerate() {
            let sphere: GpuSphere = node.gpu_sphere();
            spheres.slice(16 * k..16 * k + 16).copy_from_slice(bytemuck::bytes_of(&sphere));
            let [r, g, b, _] = cartoon.colors.get(k).copied().unwrap_or([255; 4]);
            let alpha = if node.joint { JOINT_ALPHA } else { SURFACE_ALPHA };
            let occlusion = cartoon.occlusion.get(k).copied().unwrap_or(unoccluded);
            let look = GpuAtomLook { color: pack_srgb8([r, g, b, alpha]), occlusion };
            looks.slice(8 * k..8 * k + 8).copy_from_slice(bytemuck::bytes_of(&look));
            gpu.occluded_parts[1] |= occlusion != unoccluded;
        }
    } else if nodes.is_empty() {
        gpu.occluded_parts[1] = false;
    }
    gpu.occluded = gpu.occluded_parts.contains(&true);
    gpu.revision = revision;
    if let Some(fresh) = fresh {
        commands.insert_resource(fresh);
    }
}

/// `count` segment records as primitives `first..`, straight into the queue's staging memory.
fn write_segments(
    queue: &RenderQueue,
    buffer: &Buffer,
    first: u32,
    records: impl Iterator<Item = GpuSegment>,
    count: usize,
) {
    let stride = size_of::<GpuSegment>();
    let Some(size) = std::num::NonZeroU64::new((stride * count) as u64) else { return };
    let offset = (size_of::<GpuSphere>() * first as usize) as u64;
    let Some(mut view) = queue.write_buffer_with(buffer, offset, size) else { return };
    for (k, record) in records.enumerate().take(count) {
        view.slice(stride * k..stride * (k + 1)).copy_from_slice(bytemuck::bytes_of(&record));
    }
}

/// Plain records from primitive `first` on.
fn write_records<T: bytemuck::Pod>(queue: &RenderQueue, buffer: &Buffer, first: u32, records: &[T]) {
    if !records.is_empty() {
        queue.write_buffer(buffer, (size_of::<GpuSphere>() * first as usize) as u64, bytemuck::cast_slice(records));
    }
}

fn allocate(
    device: &RenderDevice,
    pipeline_cache: &PipelineCache,
    layout: &BindGroupLayoutDescriptor,
    count: u32,
    atlas: [u32; 3],
) -> GpuPrimitives {
    // A zero-sized binding is invalid; keep room for one primitive. The looks keep room for as
    // many spheres as there are primitives, so that one capacity says when both must grow.
    let capacity = count.max(1);
    let buffer = |label, stride: usize| {
        device.create_buffer(&BufferDescriptor {
            label: Some(label),
            size: stride as u64 * capacity as u64,
            usage: BufferUsages::STORAGE | BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    };
    let primitives = buffer("primitives", size_of::<GpuSphere>());
    let looks = buffer("atom_looks", size_of::<GpuAtomLook>());
    let atlas = SurfaceAtlas::new(device, atlas);
    let bind_group = device.create_bind_group(
        "atom_bind_group",
        &pipeline_cache.get_bind_group_layout(layout),
        &BindGroupEntries::sequential((
            primitives.as_entire_binding(),
            looks.as_entire_binding(),
            &atlas.distance_view,
            &atlas.color_view,
            &atlas.sampler,
        )),
    );
    GpuPrimitives {
        primitives,
        looks,
        occluded: false,
        occluded_parts: [false; 2],
        layout: PrimitiveLayout::default(),
        capacity,
        atlas,
        bind_group,
        revision: AtomRevision::default(),
    }
}
