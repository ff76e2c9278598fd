//! Draw order for coverage depth of field: per view, every primitive (of every kind, and with
//! outlines their halos) sorted back to front by the view depth of its centre (a segment's: its
//! middle's; docs/method.md "Compositing"), so that the shells composite with "over". An entry
//! is the primitive's index tagged with its kind ([`Kind::entry`]). The lens-mask mode draws in
//! the same order, so that its
//! per-pixel lists come out nearly sorted front to back (render/lens_mask/lens_mask.wgsl). Sorted during
//! extraction straight from the atom components into the queue's staging memory, and only when
//! the camera or the atoms moved.

use super::depth_order::DepthSorter;
use super::primitives::{scene_layout, segment_ends, surface_record_depths};
use crate::optics::DofMode;
use crate::optics::MeanNormalFit;
use crate::optics::outline::{Outline, halo_sphere};
use crate::render::dof::DepthOfFieldSettings;
use crate::render::gpu_types::GpuMeanNormalRow;
use crate::render::view::MoleculeView;
use crate::scene::{AtomIndex, AtomPosition, AtomRadius, AtomRevision, CartoonShape, DrawnBonds, SurfaceShape};
use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use bevy::render::Extract;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderDevice, RenderQueue};
use bevy::render::sync_world::RenderEntity;

/// Layout of a draw order's bind group (group 2 of the shell pipeline, 3 of the lens-mask build):
/// the order, and the lens-averaged normal's fit that lit shells read.
#[derive(Resource)]
pub struct DrawOrderLayout(pub BindGroupLayoutDescriptor);

/// The mean normal's fit of `optics::lens_average`, built and uploaded once.
#[derive(Resource)]
pub struct MeanNormalFitBuffer(Buffer);

/// Uploads the lens-averaged mean normal's fit (once, at start-up).
pub fn init_mean_normal_fit(mut commands: Commands, device: Res<RenderDevice>) {
    let rows: &[GpuMeanNormalRow] = &MeanNormalFit::get().rows;
    let buffer = device.create_buffer_with_data(&BufferInitDescriptor {
        label: Some("mean_normal_fit"),
        contents: bytemuck::cast_slice(rows),
        usage: BufferUsages::STORAGE,
    });
    commands.insert_resource(MeanNormalFitBuffer(buffer));
}

struct GpuDrawOrder {
    buffer: Buffer,
    capacity: u32,
    count: u32,
    bind_group: BindGroup,
    /// The entries' view depths, in the order's (farthest first), for coverage, which splits it
    /// (empty in lens-mask).
    depths: Vec<f32>,
    /// What the order was sorted for: camera matrix, the revisions of the atom geometry, bonds,
    /// cartoon and surfaces, the focus distance, entries, and the halos' width, depth jump and
    /// angle.
    key: ([f32; 16], [u64; 4], u32, u32, Option<[u32; 3]>),
}

/// Draw orders by render-world view entity.
#[derive(Resource, Default)]
pub struct DrawOrders(HashMap<Entity, GpuDrawOrder>);

impl DrawOrders {
    /// The order's bind group for a view, if it covers `count` atoms and bonds.
    pub fn for_view(&self, view: Entity, count: u32) -> Option<&BindGroup> {
        self.0.get(&view).filter(|o| o.count == count).map(|o| &o.bind_group)
    }

    /// The view depths of a view's order, farthest first, if it covers `count` atoms and bonds.
    pub fn depths(&self, view: Entity, count: u32) -> Option<&[f32]> {
        self.0.get(&view).filter(|o| o.count == count).map(|o| o.depths.as_slice())
    }
}

/// Sorts each view's atoms back to front when its camera or the atoms moved, and uploads the order.
pub fn extract_draw_orders(
    cameras: Extract<
        Query<(RenderEntity, &GlobalTransform, &DepthOfFieldSettings, &MoleculeView, &Camera, &Projection)>,
    >,
    atoms: Extract<Query<(&AtomIndex, &AtomPosition, &AtomRadius)>>,
    bonds: Extract<Res<DrawnBonds>>,
    cartoon: Extract<Res<CartoonShape>>,
    surfaces: Extract<Res<SurfaceShape>>,
    revision: Extract<Res<AtomRevision>>,
    mut orders: ResMut<DrawOrders>,
    layout: Res<DrawOrderLayout>,
    fit: Res<MeanNormalFitBuffer>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
    mut sorter: Local<DepthSorter>,
    mut depths: Local<Vec<f32>>,
) {
    let atom_count = atoms.iter().len();
    // The primitives' order (`scene_layout`): atoms, cartoon nodes, bonds, the tube's
    // cylinders, the ribbons' segments, the surfaces' records.
    let scene = scene_layout(atom_count, &bonds, &cartoon, &surfaces);
    let primitives = scene.total();
    let sorted_views: Vec<_> =
        cameras.iter().filter(|(_, _, dof, ..)| matches!(dof.mode, DofMode::Coverage | DofMode::LensMask)).collect();
    orders.0.retain(|view, _| sorted_views.iter().any(|(v, ..)| v == view));
    for (view, transform, dof, settings, camera, projection) in sorted_views {
        // With outlines, each primitive's halo after all of them (`GpuOutline::first`), sorted
        // where the shaders build it: from the eye, its width the angle of the view's pixels.
        let halos = settings.outline.and_then(|o| Some((o, halo_angle(&o, camera, projection)?)));
        let count = primitives * (1 + halos.is_some() as u32);
        let halo_key = halos.map(|(o, angle)| [o.width_pixels, o.depth_jump, angle].map(f32::to_bits));
        let matrix = transform.to_matrix().to_cols_array();
        // The surfaces' whole records sort by the focal plane; without surfaces a focus pull
        // (autofocus, keyframes) sorts nothing again.
        let revisions = [revision.geometry, revision.bonds, revision.cartoon, revision.surface];
        let focus_key = if surfaces.surfaces.is_empty() { 0 } else { dof.lens.focus_distance.to_bits() };
        let key = (matrix, revisions, focus_key, count, halo_key);
        if orders.0.get(&view).is_some_and(|o| o.key == key) {
            continue;
        }
        let eye = transform.translation();
        let forward = transform.forward().as_vec3();
        depths.clear();
        depths.resize(atom_count, 0.0);
        for (index, position, _) in &atoms {
            if let Some(d) = depths.get_mut(index.0 as usize) {
                *d = forward.dot(position.0 - eye);
            }
        }
        let nodes = &cartoon.cartoon.nodes;
        depths.extend(nodes.iter().map(|n| forward.dot(n.position - eye)));
        // Depth is linear: a segment's middle lies at the mean of its spheres' depths (the
        // spheres' from `first` on: the primitives', or their halos').
        let push_bonds = |depths: &mut Vec<f32>, first: usize| {
            for ends in segment_ends(&bonds, &cartoon) {
                let [a, b] = ends.map(|i| depths.get(first + i as usize).copied().unwrap_or(0.0));
                depths.push(0.5 * (a + b));
            }
        };
        push_bonds(&mut depths, 0);
        let focus = dof.lens.focus_distance;
        depths.extend(surface_record_depths(&surfaces, eye, forward, focus));
        if let Some((outline, angle)) = halos {
            // Each halo behind its primitive by its depth bias.
            let bias = |centre: Vec3, radius: f32| halo_sphere(centre, radius, eye, angle, outline.depth_jump).1;
            let first = depths.len();
            depths.resize(first + atom_count, 0.0);
            for (index, position, radius) in &atoms {
                let i = index.0 as usize;
                if i < atom_count {
                    depths[first + i] = depths[i] + bias(position.0, radius.0);
                }
            }
            for (k, node) in nodes.iter().enumerate() {
                let depth = depths[atom_count + k] + bias(node.position, node.gpu_sphere().w);
                depths.push(depth);
            }
            push_bonds(&mut depths, first);
            // A surface has no halo (its shaders cull them); they sort with their records.
            depths.extend(surface_record_depths(&surfaces, eye, forward, focus));
        }
        let order = sorter.back_to_front(depths.iter().copied());
        if orders.0.get(&view).is_none_or(|o| o.capacity < count) {
            let capacity = count.max(1);
            let buffer = device.create_buffer(&BufferDescriptor {
                label: Some("atom_draw_order"),
                size: 4 * capacity as u64,
                usage: BufferUsages::STORAGE | BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind_group = device.create_bind_group(
                "atom_draw_order_bind_group",
                &pipeline_cache.get_bind_group_layout(&layout.0),
                &BindGroupEntries::sequential((buffer.as_entire_binding(), fit.0.as_entire_binding())),
            );
            orders.0.insert(view, GpuDrawOrder { buffer, capacity, count: 0, bind_group, depths: Vec::new(), key });
        }
        let gpu = orders.0.get_mut(&view).expect("inserted above");
        // The sorter numbers the primitives as the buffer does (and the halos so after
        // theirs); the shaders tell their kinds by their entries' bits.
        for entry in order.iter_mut() {
            *entry = scene.kind_of(*entry % primitives).entry(*entry);
        }
        if let Some(size) = std::num::NonZeroU64::new(4 * count as u64)
            && let Some(mut staging) = queue.write_buffer_with(&gpu.buffer, 0, size)
        {
            staging.copy_from_slice(bytemuck::cast_slice(order));
        }
        // Only coverage splits its order by depth (its coarse shells).
        gpu.depths.clear();
        if dof.mode == DofMode::Coverage {
            gpu.depths.extend(sorter.sorted_depths());
        }
        gpu.count = count;
        gpu.key = key;
    }
}

/// The angle the outline's width spans ([`Outline::angle`]) from the camera's perspective
/// projection and viewport height, as the render world's view has them.
fn halo_angle(outline: &Outline, camera: &Camera, projection: &Projection) -> Option<f32> {
    let Projection::Perspective(perspective) = projection else { return None };
    let height = camera.physical_viewport_size()?.y as f32;
    Some(outline.angle(1.0 / (perspective.fov * 0.5).tan(), height))
}
