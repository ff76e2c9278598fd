//! The views' cameras for the atom passes: one dynamic-offset slot per molecule view
//! ([`AtomView`]) and per reference lens sample, written once a frame; and [`AtomDraw`], what
//! every pass draws with and where it reports a view drawn.

use super::pipeline::PrimitivePipeline;
use super::primitives::GpuPrimitives;
use crate::optics::{DofMode, Lens};
use crate::render::dof::DepthOfFieldSettings;
use crate::render::gpu_types::{ALL_DEPTHS, GpuOutline, GpuViewParams, pack_srgb8};
use crate::render::view::{DrawnFrames, MoleculeView};
use bevy::platform::collections::HashSet;
use bevy::prelude::*;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderDevice, RenderQueue};
use bevy::render::view::ExtractedView;
use std::sync::Mutex;
use std::sync::atomic::Ordering;

/// The steps of the views' cameras each frame: every molecule view's own ([`AtomView`]), then
/// what modes add (the reference's lens samples), then the upload.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum AtomViewSystems {
    /// Each molecule view's own camera.
    Start,
    /// Cameras the modes add (the reference's lens samples).
    AddCameras,
    /// The upload.
    Write,
}

/// The cameras of all views (and lens samples) this frame, one dynamic-offset slot each:
/// `prepare_atom_views` starts them with each view's own, passes add theirs (the reference's
/// lens samples), `write_atom_view_uniforms` uploads them.
#[derive(Resource, Default)]
pub struct PrimitiveViewUniforms {
    buffer: DynamicUniformBuffer<GpuViewParams>,
    /// Group 0 of every atom pass, once uploaded.
    pub bind_group: Option<BindGroup>,
}

impl PrimitiveViewUniforms {
    /// Adds a camera; its dynamic offset.
    pub fn push(&mut self, params: &GpuViewParams) -> u32 {
        self.buffer.push(params)
    }
}

/// A molecule view's slot in the shared camera uniforms this frame (group 0, a dynamic
/// offset), which every atom pass draws with.
#[derive(Component, Clone, Copy, Debug)]
pub struct AtomView {
    /// The dynamic offset of the view's camera.
    pub uniform_offset: u32,
    /// The primitives it draws: with outlines each primitive's halo too
    /// ([`GpuPrimitives::drawn_count`]).
    pub primitives: u32,
}

/// Which views the atom passes drew into this frame (a capture is only complete once its
/// view was drawn with compiled pipelines).
#[derive(Resource, Default)]
pub struct PrimitiveDrawLog(pub Mutex<HashSet<Entity>>);

impl PrimitiveDrawLog {
    /// Notes that `view` was drawn this frame.
    pub fn record(&self, view: Entity) {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).insert(view);
    }
}

/// What every atom pass draws with: the atoms, the views' cameras and the pipelines, and
/// where it reports that it has drawn a view completely (the view goes into the draw log, which
/// captures wait for, and the frame counts in [`DrawnFrames`] if it held atoms).
#[derive(bevy::ecs::system::SystemParam)]
pub struct AtomDraw<'w> {
    atoms: Option<Res<'w, GpuPrimitives>>,
    uniforms: Res<'w, PrimitiveViewUniforms>,
    /// The render world's pipelines, for passes to look theirs up.
    pub pipeline_cache: Res<'w, PipelineCache>,
    log: Res<'w, PrimitiveDrawLog>,
    frames: Res<'w, DrawnFrames>,
}

impl AtomDraw<'_> {
    /// The atoms and the views' bind group (group 0), once both are uploaded.
    pub fn inputs(&self) -> Option<(&GpuPrimitives, &BindGroup)> {
        Some((self.atoms.as_deref()?, self.uniforms.bind_group.as_ref()?))
    }

    /// Reports `view` drawn completely, with `atoms` atoms in it.
    pub fn drawn(&self, view: Entity, atoms: u32) {
        if atoms > 0 {
            self.frames.0.fetch_add(1, Ordering::Relaxed);
        }
        self.log.record(view);
    }
}

/// Half-width of the focal-plane overlay's line, pixels.
const FOCAL_PLANE_LINE_PIXELS: f32 = 1.25;

/// The focal-plane overlay of a view (`GpuViewParams::focal_plane`): with the vertical
/// focal length `P[1][1]`, a pixel spans `2 z / (P[1][1] H)` Å at depth z.
pub fn focal_plane_overlay(
    settings: &MoleculeView,
    dof: Option<&DepthOfFieldSettings>,
    clip_from_view: Mat4,
    height: u32,
) -> Vec2 {
    match dof {
        Some(dof) if settings.show_focal_plane => Vec2::new(
            dof.lens.focus_distance,
            FOCAL_PLANE_LINE_PIXELS * 2.0 / (clip_from_view.y_axis.y * height.max(1) as f32),
        ),
        _ => Vec2::ZERO,
    }
}

/// A view's camera for the atom passes, from its matrices, shading, lens and outlines.
pub fn view_params(
    view_from_world: Mat4,
    clip_from_view: Mat4,
    settings: &MoleculeView,
    lens: Option<Lens>,
    focal_plane: Vec2,
    outline: GpuOutline,
) -> GpuViewParams {
    GpuViewParams {
        clip_from_view,
        view_from_world,
        shading: settings.shading as u32,
        focus_distance: lens.map_or(1.0, |l| l.focus_distance),
        aperture_radius: lens.map_or(0.0, |l| l.aperture_radius),
        focal_plane,
        depth_range: ALL_DEPTHS,
        outline,
    }
}

/// How a view's outlines are built (the same for its lens samples): from its own eye and
/// projection, the halos numbered after the `atoms`' primitives.
pub fn outline_params(view: &ExtractedView, settings: &MoleculeView, atoms: Option<&GpuPrimitives>) -> GpuOutline {
    match (settings.outline, atoms) {
        (Some(outline), Some(atoms)) => GpuOutline {
            eye: view.world_from_view.translation().extend(outline.depth_jump),
            angle: outline.angle(view.clip_from_view.y_axis.y, view.viewport.w as f32),
            color: pack_srgb8([outline.color[0], outline.color[1], outline.color[2], 255]),
            first: atoms.primitive_count(),
        },
        _ => GpuOutline::NONE,
    }
}

/// A molecule view's own camera for the atom passes, as [`prepare_atom_views`] gives it.
pub fn own_view_params(
    view: &ExtractedView,
    settings: &MoleculeView,
    dof: Option<&DepthOfFieldSettings>,
    atoms: Option<&GpuPrimitives>,
) -> GpuViewParams {
    let view_from_world = view.world_from_view.to_matrix().inverse();
    let overlay = focal_plane_overlay(settings, dof, view.clip_from_view, view.viewport.w);
    let coverage_lens = dof.filter(|d| matches!(d.mode, DofMode::Coverage | DofMode::LensMask)).map(|d| d.lens);
    let outline = outline_params(view, settings, atoms);
    view_params(view_from_world, view.clip_from_view, settings, coverage_lens, overlay, outline)
}

/// Gives every molecule view its camera slot ([`AtomView`]) for this frame, first in the
/// shared uniforms (modes add their own cameras after it, before they are written).
pub fn prepare_atom_views(
    mut commands: Commands,
    views: Query<(Entity, &ExtractedView, &MoleculeView, Option<&DepthOfFieldSettings>)>,
    atoms: Option<Res<GpuPrimitives>>,
    mut uniforms: ResMut<PrimitiveViewUniforms>,
) {
    uniforms.buffer.clear();
    let atoms = atoms.as_deref();
    for (entity, view, settings, dof) in &views {
        let uniform_offset = uniforms.push(&own_view_params(view, settings, dof, atoms));
        let primitives = atoms.map_or(0, |a| a.drawn_count(settings.outline.is_some()));
        commands.entity(entity).insert(AtomView { uniform_offset, primitives });
    }
}

/// Uploads the cameras every view and pass added this frame.
pub fn write_atom_view_uniforms(
    mut uniforms: ResMut<PrimitiveViewUniforms>,
    pipeline: Res<PrimitivePipeline>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    uniforms.buffer.write_buffer(&device, &queue);
    let layout = pipeline_cache.get_bind_group_layout(&pipeline.layouts().0);
    uniforms.bind_group = uniforms
        .buffer
        .binding()
        .map(|binding| device.create_bind_group("atom_view_bind_group", &layout, &BindGroupEntries::single(binding)));
}
