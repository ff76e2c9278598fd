//! What every pass over the primitives shares: the primitives on the GPU (`primitives`, with the
//! surfaces' atlas `surface_atlas`), the
//! back-to-front draw order (`draw_order`, `depth_order`), the primitive pipeline and its
//! layouts (`pipeline`), and the views' cameras (`views`). The modes (coverage, reference, lens-mask) meet here and in the shared
//! view components, never in each other.

pub mod depth_order;
pub mod draw_order;
pub mod passes;
pub mod pipeline;
pub mod primitives;
pub mod surface_atlas;
pub mod views;

use crate::render::view::{MoleculeView, remove_with};
use bevy::prelude::*;
use bevy::render::render_resource::SpecializedRenderPipelines;
use bevy::render::{ExtractSchedule, GpuResourceAppExt, Render, RenderApp, RenderStartup, RenderSystems};
use views::AtomViewSystems;

/// Vertices of the quad most atom passes draw per atom (a triangle strip).
pub const QUAD_VERTICES: u32 = 4;

/// The shared drawing: atom and draw-order extraction, the primitive pipeline's layouts, and the
/// views' cameras, each frame in the order of [`AtomViewSystems`].
pub struct DrawPlugin;

impl Plugin for DrawPlugin {
    fn build(&self, app: &mut App) {
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<MoleculeView, views::AtomView>);
        render_app
            .init_gpu_resource::<SpecializedRenderPipelines<pipeline::PrimitivePipeline>>()
            .init_resource::<views::PrimitiveViewUniforms>()
            .init_resource::<views::PrimitiveDrawLog>()
            .init_resource::<draw_order::DrawOrders>()
            .configure_sets(
                Render,
                (AtomViewSystems::Start, AtomViewSystems::AddCameras, AtomViewSystems::Write)
                    .chain()
                    .in_set(RenderSystems::PrepareResources),
            )
            .add_systems(RenderStartup, (pipeline::init_primitive_pipeline, draw_order::init_mean_normal_fit))
            .add_systems(ExtractSchedule, (primitives::extract_primitives, draw_order::extract_draw_orders))
            .add_systems(
                Render,
                (
                    views::prepare_atom_views.in_set(AtomViewSystems::Start),
                    views::write_atom_view_uniforms.in_set(AtomViewSystems::Write),
                ),
            );
    }
}
