//! Rendering: atom entities are extracted into GPU buffers and drawn by our own passes in
//! Bevy's `Core3d` schedule: sharp impostors, coverage depth of field (core and shell
//! passes), or the accumulation reference; Bevy's image-based depth of field is the baseline.
//! Views can be read back to the CPU.

pub mod atoms;
pub mod camera;
pub mod capture;
pub mod coverage;
pub mod depth_order;
pub mod dof;
pub mod gpu_types;
pub mod impostor;
pub mod lens_mask;
pub mod reference;
pub mod shaders;

pub use crate::optics::DofMode;
pub use capture::{CaptureView, FrameCapture, WaitForGpuEachFrame};
pub use dof::{DepthOfFieldSettings, PixelJitter};
pub use gpu_types::Shading;
pub use lens_mask::{LensMaskBudget, LensMaskReadout, LensMaskStats};

use bevy::core_pipeline::core_3d::{main_opaque_pass_3d, main_transparent_pass_3d};
use bevy::core_pipeline::{Core3d, Core3dSystems};
use bevy::prelude::*;
use bevy::render::extract_component::{ExtractComponent, ExtractComponentPlugin};
use bevy::render::render_resource::SpecializedRenderPipelines;
use bevy::render::{ExtractSchedule, Render, RenderApp, RenderStartup, RenderSystems};
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

/// Frames in which the impostor pass drew atoms into some view, shared by both worlds (the app
/// waits on it before a screenshot).
#[derive(Resource, Clone, Default)]
pub struct DrawnFrames(pub Arc<AtomicU64>);

/// Put on a camera to draw the molecule in it.
#[derive(Component, Clone, Copy, Debug, Default, ExtractComponent)]
pub struct MoleculeView {
    pub shading: Shading,
    /// Marks where the focal plane cuts the atoms (shaders/focal_plane.wgsl).
    pub show_focal_plane: bool,
}

pub struct MoleculeRenderPlugin;

impl Plugin for MoleculeRenderPlugin {
    fn build(&self, app: &mut App) {
        shaders::register_shaders(app);
        app.add_plugins((
            ExtractComponentPlugin::<MoleculeView>::default(),
            ExtractComponentPlugin::<DepthOfFieldSettings>::default(),
            ExtractComponentPlugin::<CaptureView>::default(),
            ExtractComponentPlugin::<LensMaskBudget>::default(),
            ExtractComponentPlugin::<PixelJitter>::default(),
        ))
        .add_systems(PostUpdate, dof::apply_bevy_depth_of_field)
        .add_systems(PreUpdate, lens_mask::publish_lens_mask_readouts);
        let drawn = DrawnFrames::default();
        let lens_mask_reports = lens_mask::LensMaskReports::default();
        app.insert_resource(drawn.clone()).insert_resource(lens_mask_reports.clone());
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app
            .insert_resource(drawn)
            .insert_resource(lens_mask_reports)
            .init_resource::<SpecializedRenderPipelines<impostor::ImpostorPipeline>>()
            .init_resource::<SpecializedRenderPipelines<reference::ReferencePipelines>>()
            .init_resource::<SpecializedRenderPipelines<lens_mask::LensMaskPipelines>>()
            .init_resource::<impostor::ImpostorViewUniforms>()
            .init_resource::<impostor::ImpostorDrawLog>()
            .init_resource::<coverage::DrawOrders>()
            .add_systems(
                RenderStartup,
                (
                    impostor::init_impostor_pipeline,
                    coverage::init_mean_normal_table,
                    reference::init_reference_pipelines,
                    lens_mask::init_lens_mask_pipelines.after(impostor::init_impostor_pipeline),
                ),
            )
            .add_systems(ExtractSchedule, (atoms::extract_atoms, coverage::extract_draw_orders))
            .add_systems(
                Render,
                (
                    (
                        reference::prepare_reference_accumulation,
                        impostor::prepare_atom_views,
                        reference::prepare_reference_samples,
                        impostor::write_atom_view_uniforms,
                    )
                        .chain()
                        .in_set(RenderSystems::PrepareResources),
                    capture::prepare_capture_buffers.in_set(RenderSystems::PrepareResources),
                    lens_mask::prepare_lens_masks.in_set(RenderSystems::PrepareResources),
                    (
                        lens_mask::read_lens_mask_stats,
                        capture::send_captures,
                        capture::wait_for_gpu.run_if(resource_exists::<WaitForGpuEachFrame>),
                        capture::clear_draw_log,
                    )
                        .chain()
                        .in_set(RenderSystems::Cleanup),
                ),
            )
            .add_systems(
                Core3d,
                (
                    (impostor::atom_pass, reference::reference_pass, lens_mask::lens_mask_pass)
                        .after(main_opaque_pass_3d)
                        .before(main_transparent_pass_3d),
                    capture::capture_view_textures.after(Core3dSystems::PostProcess),
                ),
            );
    }
}
