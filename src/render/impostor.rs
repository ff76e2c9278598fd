//! The atom passes that draw straight into the view: the sharp impostor pass and the two
//! passes of coverage depth of field, in Bevy's `Core3d` schedule right after the opaque mesh
//! pass and sharing its colour and depth attachments. Every atom is one instance of a quad
//! (shaders/atoms.wgsl); the fragment shaders ray-cast the spheres and write exact depth, so
//! atoms and Bevy meshes occlude each other correctly.
//!
//! Per view, `prepare_impostor_views` decides which passes run ([`AtomPasses`]), specialises
//! their pipelines and writes the view's camera (and, for the reference, one camera per lens
//! sample) into a dynamic uniform buffer.

use super::atoms::{AtomBindGroupLayout, GpuAtoms};
use super::coverage::{DrawOrderLayout, DrawOrders};
use super::dof::DepthOfFieldSettings;
use super::gpu_types::{GpuViewParams, Shading};
use super::shaders::{COVERAGE_SHADER, IMPOSTOR_SHADER, shared_shader_defs};
use super::{DrawnFrames, MoleculeView};
use crate::optics::DofMode;
use crate::optics::Lens;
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
    order_layout: BindGroupLayoutDescriptor,
}

impl ImpostorPipeline {
    /// The view and atom layouts (groups 0 and 1), for other passes over the atoms.
    pub fn layouts(&self) -> (BindGroupLayoutDescriptor, BindGroupLayoutDescriptor) {
        (self.view_layout.clone(), self.atoms_layout.clone())
    }
}

/// Which of the atom shaders a pipeline runs.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum AtomPassVariant {
    /// shaders/impostor.wgsl: opaque spheres.
    Sharp,
    /// shaders/coverage.wgsl `fs_core`: the fully covered cores, opaque.
    CoverageCore,
    /// shaders/coverage.wgsl with `SHELL`: the translucent shells, blended back to front;
    /// `averaged` adds the lens-averaged shading, needed wherever the colour varies over the
    /// atom (lit, or occluded; a flat unoccluded atom is one colour).
    CoverageShell { averaged: bool },
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct ImpostorPipelineKey {
    pub format: TextureFormat,
    pub samples: u32,
    pub variant: AtomPassVariant,
}

impl SpecializedRenderPipeline for ImpostorPipeline {
    type Key = ImpostorPipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let shell = matches!(key.variant, AtomPassVariant::CoverageShell { .. });
        let (shader, vertex_entry, fragment_entry, mut shader_defs) = match key.variant {
            AtomPassVariant::Sharp => (IMPOSTOR_SHADER, "vs_main", "fs_main", vec![]),
            AtomPassVariant::CoverageCore => (COVERAGE_SHADER, "vs_main", "fs_core", vec![]),
            AtomPassVariant::CoverageShell { averaged: false } => {
                (COVERAGE_SHADER, "vs_shell", "fs_shell", vec!["SHELL".into()])
            }
            AtomPassVariant::CoverageShell { averaged: true } => {
                (COVERAGE_SHADER, "vs_shell", "fs_shell", vec!["SHELL".into(), "LENS_AVERAGED_SHADING".into()])
            }
        };
        shader_defs.extend(shared_shader_defs());
        let mut layout = vec![self.view_layout.clone(), self.atoms_layout.clone()];
        if shell {
            layout.push(self.order_layout.clone());
        }
        RenderPipelineDescriptor {
            label: Some(format!("atom_pipeline_{:?}", key.variant).into()),
            layout,
            vertex: VertexState {
                shader: shader.clone(),
                shader_defs: shader_defs.clone(),
                entry_point: Some(vertex_entry.into()),
                ..default()
            },
            primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
            depth_stencil: Some(DepthStencilState {
                format: CORE_3D_DEPTH_FORMAT,
                // Shells are translucent: tested against the opaque depth, never written.
                depth_write_enabled: Some(!shell),
                // Reverse-Z: nearer is greater.
                depth_compare: Some(CompareFunction::GreaterEqual),
                stencil: default(),
                bias: default(),
            }),
            multisample: MultisampleState { count: key.samples, ..default() },
            fragment: Some(FragmentState {
                shader,
                shader_defs,
                entry_point: Some(fragment_entry.into()),
                targets: vec![Some(ColorTargetState {
                    format: key.format,
                    // Shells output premultiplied colour: "over" is (1, 1 - src alpha).
                    blend: shell.then_some(BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: ColorWrites::ALL,
                })],
            }),
            ..default()
        }
    }
}

pub fn init_impostor_pipeline(mut commands: Commands) {
    let view_layout = BindGroupLayoutDescriptor::new(
        "atom_view_layout",
        &BindGroupLayoutEntries::single(ShaderStages::VERTEX_FRAGMENT, uniform_buffer::<GpuViewParams>(true)),
    );
    // Spheres, and colours with occlusion (shaders/atoms.wgsl).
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
    // The draw order (vertex) and the lens-averaged normal table (fragment, lit shells).
    let order_layout = BindGroupLayoutDescriptor::new(
        "atom_order_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::VERTEX_FRAGMENT,
            (
                binding_types::storage_buffer_read_only_sized(false, None),
                binding_types::storage_buffer_read_only_sized(false, None),
            ),
        ),
    );
    commands.insert_resource(AtomBindGroupLayout(atoms_layout.clone()));
    commands.insert_resource(DrawOrderLayout(order_layout.clone()));
    commands.insert_resource(ImpostorPipeline { view_layout, atoms_layout, order_layout });
}

/// The cameras of all views (and lens samples) this frame, one dynamic-offset slot each:
/// `prepare_atom_views` starts them with each view's own, passes add theirs (the reference's
/// lens samples), `write_atom_view_uniforms` uploads them.
#[derive(Resource, Default)]
pub struct ImpostorViewUniforms {
    buffer: DynamicUniformBuffer<GpuViewParams>,
    pub bind_group: Option<BindGroup>,
}

impl ImpostorViewUniforms {
    /// Adds a camera; its dynamic offset.
    pub fn push(&mut self, params: &GpuViewParams) -> u32 {
        self.buffer.push(params)
    }
}

/// The sharp pass, or the coverage core and shell passes, of a view this frame (views in the
/// reference or lens-mask modes have their own passes).
#[derive(Component)]
pub enum SharpPasses {
    Sharp(CachedRenderPipelineId),
    Coverage { core: CachedRenderPipelineId, shell: CachedRenderPipelineId },
}

/// A molecule view's slot in the shared camera uniforms this frame (group 0, a dynamic
/// offset), which every atom pass draws with.
#[derive(Component, Clone, Copy, Debug)]
pub struct AtomView {
    pub uniform_offset: u32,
}

/// Which views the atom passes drew into this frame (a capture is only complete once its
/// view was drawn with compiled pipelines).
#[derive(Resource, Default)]
pub struct ImpostorDrawLog(pub Mutex<HashSet<Entity>>);

impl ImpostorDrawLog {
    pub fn record(&self, view: Entity) {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).insert(view);
    }
}

/// What every atom pass draws with: the atoms, the views' cameras and the pipelines, and
/// where it reports that it has drawn a view completely (the view goes into the draw log, which
/// captures wait for, and the frame counts in [`DrawnFrames`] if it held atoms).
#[derive(bevy::ecs::system::SystemParam)]
pub struct AtomDraw<'w> {
    atoms: Option<Res<'w, GpuAtoms>>,
    uniforms: Res<'w, ImpostorViewUniforms>,
    pub pipeline_cache: Res<'w, PipelineCache>,
    log: Res<'w, ImpostorDrawLog>,
    frames: Res<'w, DrawnFrames>,
}

impl AtomDraw<'_> {
    /// The atoms and the views' bind group (group 0), once both are uploaded.
    pub fn inputs(&self) -> Option<(&GpuAtoms, &BindGroup)> {
        Some((self.atoms.as_deref()?, self.uniforms.bind_group.as_ref()?))
    }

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

pub fn view_params(
    view_from_world: Mat4,
    clip_from_view: Mat4,
    settings: &MoleculeView,
    lens: Option<Lens>,
    focal_plane: Vec2,
) -> GpuViewParams {
    GpuViewParams {
        clip_from_view,
        view_from_world,
        shading: settings.shading as u32,
        focus_distance: lens.map_or(1.0, |l| l.focus_distance),
        aperture_radius: lens.map_or(0.0, |l| l.aperture_radius),
        focal_plane,
    }
}

pub fn prepare_atom_views(
    mut commands: Commands,
    views: Query<(Entity, &ExtractedView, &ViewTarget, &Msaa, &MoleculeView, Option<&DepthOfFieldSettings>)>,
    mut uniforms: ResMut<ImpostorViewUniforms>,
    pipeline: Res<ImpostorPipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<ImpostorPipeline>>,
    pipeline_cache: Res<PipelineCache>,
    atoms: Option<Res<GpuAtoms>>,
) {
    uniforms.buffer.clear();
    let occluded = atoms.is_some_and(|a| a.occluded);
    for (entity, view, target, msaa, settings, dof) in &views {
        let view_from_world = view.world_from_view.to_matrix().inverse();
        let overlay = focal_plane_overlay(settings, dof, view.clip_from_view, view.viewport.w);
        let coverage_lens = dof.filter(|d| matches!(d.mode, DofMode::Coverage | DofMode::LensMask)).map(|d| d.lens);
        let uniform_offset =
            uniforms.push(&view_params(view_from_world, view.clip_from_view, settings, coverage_lens, overlay));
        let mut specialize = |variant| {
            let key = ImpostorPipelineKey { format: target.main_texture_format(), samples: msaa.samples(), variant };
            pipelines.specialize(&pipeline_cache, &pipeline, key)
        };
        let mut view = commands.entity(entity);
        view.insert(AtomView { uniform_offset });
        match dof.map(|d| d.mode) {
            Some(DofMode::Reference | DofMode::LensMask) => {
                view.remove::<SharpPasses>();
            }
            Some(DofMode::Coverage) => {
                let averaged = settings.shading == Shading::Lit || occluded;
                view.insert(SharpPasses::Coverage {
                    core: specialize(AtomPassVariant::CoverageCore),
                    shell: specialize(AtomPassVariant::CoverageShell { averaged }),
                });
            }
            _ => {
                view.insert(SharpPasses::Sharp(specialize(AtomPassVariant::Sharp)));
            }
        }
    }
}

/// Uploads the cameras every view and pass added this frame.
pub fn write_atom_view_uniforms(
    mut uniforms: ResMut<ImpostorViewUniforms>,
    pipeline: Res<ImpostorPipeline>,
    pipeline_cache: Res<PipelineCache>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    uniforms.buffer.write_buffer(&device, &queue);
    let layout = pipeline_cache.get_bind_group_layout(&pipeline.view_layout);
    uniforms.bind_group = uniforms
        .buffer
        .binding()
        .map(|binding| device.create_bind_group("atom_view_bind_group", &layout, &BindGroupEntries::single(binding)));
}

/// The sharp pass, or the coverage core and shell passes, straight into the view.
pub fn atom_pass(
    view: ViewQuery<(&ViewTarget, &ViewDepthTexture, &AtomView, &SharpPasses, &ExtractedCamera)>,
    orders: Res<DrawOrders>,
    draw: AtomDraw,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, depth, atom_view, passes, camera) = view.into_inner();
    let Some((atoms, view_bind_group)) = draw.inputs() else { return };
    let pipeline_cache = &draw.pipeline_cache;
    // (pipeline, bind group 2) per draw, all ready or nothing is drawn.
    let draws: [Option<(&RenderPipeline, Option<&BindGroup>)>; 2] = match passes {
        SharpPasses::Sharp(id) => {
            let Some(p) = pipeline_cache.get_render_pipeline(*id) else { return };
            [Some((p, None)), None]
        }
        SharpPasses::Coverage { core, shell } => {
            let (Some(core), Some(shell), Some(order)) = (
                pipeline_cache.get_render_pipeline(*core),
                pipeline_cache.get_render_pipeline(*shell),
                orders.for_view(view_entity, atoms.count),
            ) else {
                return;
            };
            [Some((core, None)), Some((shell, Some(order)))]
        }
    };
    if atoms.count > 0 {
        let mut pass = ctx.begin_tracked_render_pass(RenderPassDescriptor {
            label: Some("atom_pass"),
            color_attachments: &[Some(target.get_color_attachment())],
            depth_stencil_attachment: Some(depth.get_attachment(StoreOp::Store)),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some(viewport) = camera.viewport.as_ref() {
            pass.set_camera_viewport(viewport);
        }
        pass.set_bind_group(0, view_bind_group, &[atom_view.uniform_offset]);
        pass.set_bind_group(1, &atoms.bind_group, &[]);
        for (pipeline, order) in draws.into_iter().flatten() {
            pass.set_render_pipeline(pipeline);
            if let Some(order) = order {
                pass.set_bind_group(2, order, &[]);
            }
            pass.draw(0..4, 0..atoms.count);
        }
    }
    draw.drawn(view_entity, atoms.count);
}
