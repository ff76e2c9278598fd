//! The passes that draw straight into the view: the sharp impostor pass (no depth of field,
//! and the image Bevy's baseline blurs) and the two passes of coverage depth of field
//! (docs/method.md "The shell and its opacity"), in Bevy's `Core3d` schedule right after the
//! opaque mesh pass and sharing its colour and depth attachments. The fragment shaders ray-cast
//! the spheres and write exact depth, so atoms and Bevy meshes occlude each other correctly.

use crate::optics::DofMode;
use crate::render::dof::DepthOfFieldSettings;
use crate::render::draw::QUAD_VERTICES;
use crate::render::draw::atoms::GpuAtoms;
use crate::render::draw::draw_order::DrawOrders;
use crate::render::draw::pipeline::{
    AtomPassVariant, ImpostorPipeline, ImpostorPipelineKey, OpaquePipelines, ShellShading,
};
use crate::render::draw::views::{AtomDraw, AtomView};
use crate::render::gpu_types::Shading;
use crate::render::shaders::BondKinds;
use crate::render::view::{MoleculeView, remove_with};
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, ViewQuery};
use bevy::render::view::{Msaa, ViewDepthTexture, ViewTarget};
use bevy::render::{Render, RenderApp, RenderSystems};

/// The sharp and coverage passes.
pub struct CoveragePlugin;

impl Plugin for CoveragePlugin {
    fn build(&self, app: &mut App) {
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<MoleculeView, SharpPasses>);
        render_app
            .add_systems(Render, prepare_sharp_passes.in_set(RenderSystems::PrepareResources))
            .add_systems(Core3d, atom_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// The sharp pass, or the coverage core and shell passes, of a view this frame (views in the
/// reference or lens-mask modes have their own passes). Each opaque pass draws the atoms, then
/// the bonds where there are bonds; the shells of both come in one sorted draw.
#[derive(Component)]
pub enum SharpPasses {
    /// One opaque pass of sharp spheres (and cylinders).
    Sharp(OpaquePipelines),
    /// The coverage method: opaque cores, then translucent shells blended back to front.
    Coverage {
        /// The cores' pipelines.
        core: OpaquePipelines,
        /// The shells' pipeline.
        shell: CachedRenderPipelineId,
    },
}

/// Decides the passes of each view that draws straight into its target: sharp (no depth of
/// field, or Bevy's blur of the sharp image) or coverage (cores and shells); the reference and
/// lens-mask draw their own.
pub fn prepare_sharp_passes(
    mut commands: Commands,
    views: Query<(Entity, &ViewTarget, &Msaa, &MoleculeView, Option<&DepthOfFieldSettings>)>,
    pipeline: Res<ImpostorPipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<ImpostorPipeline>>,
    pipeline_cache: Res<PipelineCache>,
    atoms: Option<Res<GpuAtoms>>,
) {
    let occluded = atoms.as_ref().is_some_and(|a| a.occluded);
    let bonds = atoms.map_or(BondKinds::None, |a| a.bond_kinds());
    for (entity, target, msaa, settings, dof) in &views {
        let key = |variant| ImpostorPipelineKey {
            format: target.main_texture_format(),
            samples: msaa.samples(),
            variant,
            bonds,
        };
        let mut opaque =
            |variant| OpaquePipelines::specialize(&mut pipelines, &pipeline_cache, &pipeline, key(variant));
        let mut view = commands.entity(entity);
        match dof.map(|d| d.mode) {
            Some(DofMode::Reference | DofMode::LensMask) => {
                view.remove::<SharpPasses>();
            }
            Some(DofMode::Coverage) => {
                let shading = match (settings.shading, occluded) {
                    (Shading::Lit, _) => ShellShading::LitAveraged,
                    (Shading::Flat, true) => ShellShading::FlatAveraged,
                    (Shading::Flat, false) => ShellShading::Uniform,
                };
                let core = opaque(AtomPassVariant::CoverageCore);
                let shell =
                    pipelines.specialize(&pipeline_cache, &pipeline, key(AtomPassVariant::CoverageShell(shading)));
                view.insert(SharpPasses::Coverage { core, shell });
            }
            _ => {
                view.insert(SharpPasses::Sharp(opaque(AtomPassVariant::Sharp)));
            }
        }
    }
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
    // The opaque draws: atoms, then bonds.
    let opaque = |p: &OpaquePipelines| Some(p.draws(pipeline_cache, atoms)?.map(|d| d.map(|(p, n)| (p, n, None))));
    // (pipeline, instances, bind group 2) per draw, all ready or nothing is drawn.
    let draws: [Option<(&RenderPipeline, std::ops::Range<u32>, Option<&BindGroup>)>; 3] = match passes {
        SharpPasses::Sharp(p) => {
            let Some([atom_draw, bond_draw]) = opaque(p) else { return };
            [atom_draw, bond_draw, None]
        }
        SharpPasses::Coverage { core, shell } => {
            let shells = atoms.primitive_count();
            let (Some([atom_draw, bond_draw]), Some(shell), Some(order)) =
                (opaque(core), pipeline_cache.get_render_pipeline(*shell), orders.for_view(view_entity, shells))
            else {
                return;
            };
            [atom_draw, bond_draw, Some((shell, 0..shells, Some(order)))]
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
        for (pipeline, instances, order) in draws.into_iter().flatten() {
            pass.set_render_pipeline(pipeline);
            if let Some(order) = order {
                pass.set_bind_group(2, order, &[]);
            }
            pass.draw(0..QUAD_VERTICES, instances);
        }
    }
    draw.drawn(view_entity, atoms.count);
}
