//! The two passes of coverage depth of field (docs/method.md "The shell and its opacity"),
//! straight into the view in Bevy's `Core3d` schedule right after the opaque mesh pass and
//! sharing its colour and depth attachments. The fragment shaders ray-cast the primitives and
//! write exact depth, so primitives and Bevy meshes occlude each other correctly. Shells
//! blurred past a few pixels are drawn at a coarser resolution ([`coarse`]).

pub mod coarse;

use crate::optics::DofMode;
use crate::render::dof::DepthOfFieldSettings;
use crate::render::draw::draw_order::DrawOrders;
use crate::render::draw::passes::{begin_pass, draw_atoms, view_pass};
use crate::render::draw::pipeline::{
    OpaquePipelines, PrimitivePass, PrimitivePipeline, PrimitivePipelineKey, ShellShading,
};
use crate::render::draw::primitives::{GpuPrimitives, scene_kinds};
use crate::render::draw::views::{AtomDraw, AtomView, AtomViewSystems, PrimitiveViewUniforms, own_view_params};
use crate::render::gpu_types::{GpuViewParams, Shading};
use crate::render::view::{MoleculeView, remove_with};
use bevy::asset::embedded_asset;
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_phase::TrackedRenderPass;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, ViewQuery};
use bevy::render::view::{ExtractedView, Msaa, ViewDepthTexture, ViewTarget};
use bevy::render::{Render, RenderApp, RenderSystems};
use coarse::{CoarseMaking, CoarseShells, CoarseTarget, MIDDLE, ShellLayers};

/// The coverage passes.
pub struct CoveragePlugin;

/// Where the primitive pipeline finds the coverage passes' shader.
pub const SHADER: &str = "embedded://molfocus/render/coverage/coverage.wgsl";

impl Plugin for CoveragePlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "coverage.wgsl");
        app.add_plugins(coarse::CoarsePlugin);
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<MoleculeView, CoveragePasses>);
        render_app
            .add_systems(
                Render,
                (
                    prepare_coverage_passes.in_set(RenderSystems::PrepareResources),
                    prepare_coarse_shells.in_set(AtomViewSystems::AddCameras),
                ),
            )
            .add_systems(Core3d, coverage_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// The coverage core and shell passes of a view in the coverage mode. The cores draw each
/// kind's range with its own pipeline; the shells of every kind come in one sorted draw.
#[derive(Component)]
pub struct CoveragePasses {
    /// The cores' pipelines.
    core: OpaquePipelines,
    /// The shells' pipeline.
    shell: CachedRenderPipelineId,
    /// The cores' and the shells' pipelines into a coarse layer (one sample a pixel).
    coarse: (OpaquePipelines, CachedRenderPipelineId),
}

/// Gives each view in the coverage mode its passes' pipelines, and takes them off the others.
pub fn prepare_coverage_passes(
    mut commands: Commands,
    views: Query<(Entity, &ViewTarget, &Msaa, &MoleculeView, Option<&DepthOfFieldSettings>)>,
    pipeline: Res<PrimitivePipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<PrimitivePipeline>>,
    pipeline_cache: Res<PipelineCache>,
    atoms: Option<Res<GpuPrimitives>>,
) {
    let occluded = atoms.as_ref().is_some_and(|a| a.occluded);
    let kinds = scene_kinds(atoms.as_deref());
    for (entity, target, msaa, settings, dof) in &views {
        if dof.is_none_or(|d| d.mode != DofMode::Coverage) {
            commands.entity(entity).remove::<CoveragePasses>();
            continue;
        }
        let key = |variant| PrimitivePipelineKey {
            format: target.main_texture_format(),
            samples: msaa.samples(),
            variant,
            kinds,
        };
        let outlined = settings.outline.is_some();
        let shading = match (settings.shading, occluded) {
            (Shading::Lit, _) => ShellShading::LitAveraged,
            (Shading::Flat, true) => ShellShading::FlatAveraged,
            (Shading::Flat, false) => ShellShading::Uniform,
        };
        let (core_key, shell_key) =
            (key(PrimitivePass::CoverageCore), key(PrimitivePass::CoverageShell { shading, outlined }));
        let core = OpaquePipelines::specialize(&mut pipelines, &pipeline_cache, &pipeline, core_key);
        let shell = pipelines.specialize(&pipeline_cache, &pipeline, shell_key);
        let coarse_core = PrimitivePipelineKey { samples: 1, ..core_key };
        let coarse = (
            OpaquePipelines::specialize(&mut pipelines, &pipeline_cache, &pipeline, coarse_core),
            pipelines.specialize(&pipeline_cache, &pipeline, PrimitivePipelineKey { samples: 1, ..shell_key }),
        );
        commands.entity(entity).insert(CoveragePasses { core, shell, coarse });
    }
}

/// Splits each coverage view's shells into its coarse and fine runs ([`ShellLayers`]) and
/// gives the view its coarse layer and a camera for each layer where any shell is coarse.
#[allow(clippy::type_complexity, reason = "one query of the seven parts of a view that the split reads")]
pub fn prepare_coarse_shells(
    mut commands: Commands,
    views: Query<(Entity, &ExtractedView, &ExtractedCamera, &ViewTarget, &Msaa, &MoleculeView, &DepthOfFieldSettings)>,
    orders: Res<DrawOrders>,
    atoms: Option<Res<GpuPrimitives>>,
    pipeline_cache: Res<PipelineCache>,
    mut uniforms: ResMut<PrimitiveViewUniforms>,
    mut making: CoarseMaking,
) {
    for (entity, view, camera, target, msaa, settings, dof) in &views {
        let depths = atoms.as_ref().and_then(|a| orders.depths(entity, a.drawn_count(settings.outline.is_some())));
        // A pixel spans 2 z / (P[1][1] H) Å at depth z.
        let pixels_per_unit = 0.5 * view.clip_from_view.y_axis.y * view.viewport.w as f32;
        let layers = depths
            .filter(|_| dof.mode == DofMode::Coverage)
            .map(|depths| ShellLayers::split(depths, &dof.lens, pixels_per_unit))
            .filter(ShellLayers::any_coarse);
        match (layers, camera.physical_viewport_size) {
            (Some(layers), Some(size)) => {
                let own = own_view_params(view, settings, Some(dof), atoms.as_deref());
                let offsets =
                    layers.core_depths().map(|depth_range| uniforms.push(&GpuViewParams { depth_range, ..own }));
                let format = (target.main_texture_format(), msaa.samples());
                commands.entity(entity).insert(making.make(layers, offsets, size, format, &pipeline_cache));
            }
            _ => {
                commands.entity(entity).remove::<CoarseShells>();
            }
        }
    }
}

/// The coverage core and shell passes straight into the view; the coarse shells into their
/// layer, laid on before the fine shells (the far ones) and after them (the near ones).
pub fn coverage_pass(
    view: ViewQuery<(
        &ViewTarget,
        &ViewDepthTexture,
        &AtomView,
        &CoveragePasses,
        &ExtractedCamera,
        Option<&CoarseShells>,
    )>,
    orders: Res<DrawOrders>,
    draw: AtomDraw,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, depth, atom_view, CoveragePasses { core, shell, coarse: (coarse_core, coarse_shell) }, camera, coarse) =
        view.into_inner();
    let Some((atoms, view_bind_group)) = draw.inputs() else { return };
    let pipeline_cache = &draw.pipeline_cache;
    // The cores: each kind's range, then their halos'.
    let outlined = atom_view.primitives > atoms.primitive_count();
    let opaque =
        |p: &OpaquePipelines| Some(p.draws(pipeline_cache, atoms, outlined)?.map(|d| d.map(|(p, n)| (p, n, None))));
    let pipeline = |id: CachedRenderPipelineId| pipeline_cache.get_render_pipeline(id);
    let viewport = camera.viewport.as_ref();
    // Every pipeline of a view ready, or nothing is drawn.
    let shells = atom_view.primitives;
    let (Some(core_draws), Some(shell), Some(order)) =
        (opaque(core), pipeline(*shell), orders.for_view(view_entity, shells))
    else {
        return;
    };
    let Some(c) = coarse else {
        if atoms.primitive_count() > 0 {
            let bound = (view_bind_group, atom_view.uniform_offset, atoms);
            let mut pass = view_pass(&mut ctx, target, depth, "coverage_pass");
            draw_atoms(&mut pass, viewport, bound, &core_draws);
            draw_atoms(&mut pass, None, bound, &[Some((shell, 0..shells, Some(order)))]);
        }
        draw.drawn(view_entity, atoms.primitive_count());
        return;
    };
    let (Some(coarse_cores), Some(coarse_shell), Some(behind), Some(over)) =
        (opaque(coarse_core), pipeline(*coarse_shell), pipeline(c.behind), pipeline(c.over))
    else {
        return;
    };
    if atoms.primitive_count() > 0 {
        let bound = |run: usize| (view_bind_group, c.offsets[run], atoms);
        let runs = &c.layers.runs;
        // A coarse run: its cores and shells into its layer, cleared.
        let draw_coarse = |ctx: &mut RenderContext, k: usize, target: &CoarseTarget| {
            let mut pass = coarse_pass(ctx, target);
            draw_atoms(&mut pass, None, bound(k), &coarse_cores);
            draw_atoms(&mut pass, None, bound(k), &[Some((coarse_shell, runs[k].clone(), Some(order)))]);
        };
        // Every coarse layer into its target; then in the view's one pass the middle's
        // cores, the far layers laid behind them (farthest first), the middle's shells
        // and the near layers laid over all (nearest last).
        let layers = || c.targets.iter().enumerate().filter_map(|(k, t)| Some((k, t.as_ref()?)));
        for (k, coarse_target) in layers() {
            draw_coarse(&mut ctx, k, coarse_target);
        }
        let mut pass = view_pass(&mut ctx, target, depth, "coverage_pass");
        draw_atoms(&mut pass, viewport, bound(MIDDLE), &core_draws);
        // The composite's layout has the shells' three groups before its own.
        pass.set_bind_group(2, order, &[]);
        for (_, coarse_target) in layers().filter(|(k, _)| *k < MIDDLE) {
            lay_coarse(&mut pass, behind, coarse_target);
        }
        draw_atoms(&mut pass, None, bound(MIDDLE), &[Some((shell, runs[MIDDLE].clone(), Some(order)))]);
        for (_, coarse_target) in layers().filter(|(k, _)| *k > MIDDLE) {
            lay_coarse(&mut pass, over, coarse_target);
        }
    }
    draw.drawn(view_entity, atoms.primitive_count());
}

/// A pass into the coarse layer, cleared (the whole layer is the view's viewport).
fn coarse_pass<'a>(ctx: &'a mut RenderContext, coarse: &CoarseTarget) -> TrackedRenderPass<'a> {
    let color = RenderPassColorAttachment {
        view: &coarse.color.default_view,
        depth_slice: None,
        resolve_target: None,
        ops: Operations { load: LoadOp::Clear(LinearRgba::NONE.into()), store: StoreOp::Store },
    };
    let depth = RenderPassDepthStencilAttachment {
        view: &coarse.depth.default_view,
        depth_ops: Some(Operations { load: LoadOp::Clear(0.0), store: StoreOp::Discard }),
        stencil_ops: None,
    };
    begin_pass(ctx, "coarse_shells", color, depth)
}

/// Lays a coarse layer onto the view (the fullscreen triangle, within the pass's viewport; the
/// atom draws' groups stay bound).
fn lay_coarse<'a>(pass: &mut TrackedRenderPass<'a>, pipeline: &'a RenderPipeline, coarse: &'a CoarseTarget) {
    pass.set_render_pipeline(pipeline);
    pass.set_bind_group(3, &coarse.bind_group, &[]);
    pass.draw(0..3, 0..1);
}
