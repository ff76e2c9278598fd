//! The sharp pass: every primitive as its kind ray-casts it through the pinhole, no depth of
//! field, straight into the view in Bevy's `Core3d` schedule right after the opaque mesh pass
//! and sharing its colour and depth attachments (exact depth, so primitives and Bevy meshes
//! occlude each other). It draws the views without depth of field and the image Bevy's blur
//! baseline blurs; the reference draws its shader (`sharp.wgsl`) once per lens sample.

use crate::optics::DofMode;
use crate::render::dof::DepthOfFieldSettings;
use crate::render::draw::passes::{draw_atoms, view_pass};
use crate::render::draw::pipeline::{OpaquePipelines, PrimitivePass, PrimitivePipeline, PrimitivePipelineKey};
use crate::render::draw::primitives::{GpuPrimitives, scene_kinds};
use crate::render::draw::views::{AtomDraw, AtomView};
use crate::render::view::{MoleculeView, remove_with};
use bevy::asset::embedded_asset;
use bevy::core_pipeline::Core3d;
use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::prelude::*;
use bevy::render::camera::ExtractedCamera;
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, ViewQuery};
use bevy::render::view::{Msaa, ViewDepthTexture, ViewTarget};
use bevy::render::{Render, RenderApp, RenderSystems};

/// Where the primitive pipeline finds the sharp pass's shader.
pub const SHADER: &str = "embedded://molfocus/render/sharp/sharp.wgsl";

/// The sharp pass.
pub struct SharpPlugin;

impl Plugin for SharpPlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "sharp.wgsl");
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<MoleculeView, SharpPass>);
        render_app
            .add_systems(Render, prepare_sharp_pass.in_set(RenderSystems::PrepareResources))
            .add_systems(Core3d, sharp_pass.after(main_opaque_pass_3d).before(main_transparent_pass_3d));
    }
}

/// A sharp view's pipelines, one for each kind the scene has.
#[derive(Component)]
pub struct SharpPass(OpaquePipelines);

/// Whether a view in `mode` (none: no depth of field) is drawn sharp: without depth of field,
/// or under Bevy's image-based blur of the sharp frame.
fn drawn_sharp(mode: Option<DofMode>) -> bool {
    !matches!(mode, Some(DofMode::Coverage | DofMode::Reference | DofMode::LensMask))
}

/// Gives each sharp view its pipelines, and takes them off the others.
pub fn prepare_sharp_pass(
    mut commands: Commands,
    views: Query<(Entity, &ViewTarget, &Msaa, Option<&DepthOfFieldSettings>), With<MoleculeView>>,
    pipeline: Res<PrimitivePipeline>,
    mut pipelines: ResMut<SpecializedRenderPipelines<PrimitivePipeline>>,
    pipeline_cache: Res<PipelineCache>,
    atoms: Option<Res<GpuPrimitives>>,
) {
    let kinds = scene_kinds(atoms.as_deref());
    for (entity, target, msaa, dof) in &views {
        if !drawn_sharp(dof.map(|d| d.mode)) {
            commands.entity(entity).remove::<SharpPass>();
            continue;
        }
        let key = PrimitivePipelineKey {
            format: target.main_texture_format(),
            samples: msaa.samples(),
            variant: PrimitivePass::Sharp,
            kinds,
        };
        commands.entity(entity).insert(SharpPass(OpaquePipelines::specialize(
            &mut pipelines,
            &pipeline_cache,
            &pipeline,
            key,
        )));
    }
}

/// The sharp pass straight into the view: each kind's range, then their halos'.
pub fn sharp_pass(
    view: ViewQuery<(&ViewTarget, &ViewDepthTexture, &AtomView, &SharpPass, &ExtractedCamera)>,
    draw: AtomDraw,
    mut ctx: RenderContext,
) {
    let view_entity = view.entity();
    let (target, depth, atom_view, SharpPass(pipelines), camera) = view.into_inner();
    let Some((atoms, view_bind_group)) = draw.inputs() else { return };
    let outlined = atom_view.primitives > atoms.primitive_count();
    // Every pipeline ready, or nothing is drawn.
    let Some(draws) = pipelines.draws(&draw.pipeline_cache, atoms, outlined) else { return };
    if atoms.primitive_count() > 0 {
        let bound = (view_bind_group, atom_view.uniform_offset, atoms);
        let draws = draws.map(|d| d.map(|(p, n)| (p, n, None)));
        draw_atoms(&mut view_pass(&mut ctx, target, depth, "sharp_pass"), camera.viewport.as_ref(), bound, &draws);
    }
    draw.drawn(view_entity, atoms.primitive_count());
}
