//! Rendering: atom entities are extracted into GPU buffers and drawn by our own passes in
//! Bevy's `Core3d` schedule. One room per mode, each its own plugin, meeting only in the shared
//! drawing (`draw`: atom buffers, draw order, the atom pipeline and layouts, the views'
//! cameras) and the shared view components (`MoleculeView`, `DepthOfFieldSettings`,
//! `PixelJitter`): `coverage` (the sharp pass and coverage depth of field), `reference`,
//! `lens_mask`, and Bevy's image-based depth of field, the baseline (`bevy_blur`); `dof` holds
//! the settings they all read; `capture` reads views back to the CPU. A new mode is a new folder and one line in the plugin list below.
//! Every GPU layout is in `gpu_types`, every shader in `shaders`.

pub mod bevy_blur;
pub mod camera;
pub mod capture;
pub mod coverage;
pub mod dof;
pub mod draw;
pub mod gpu_types;
pub mod lens_mask;
pub mod reference;
pub mod shaders;
pub mod view;

pub use crate::optics::DofMode;
pub use capture::LensMaskStats;
pub use capture::{CaptureView, FrameCapture, WaitForGpuEachFrame};
pub use dof::{DepthOfFieldSettings, PixelJitter};
pub use gpu_types::Shading;
pub use lens_mask::{LensMaskBudget, LensMaskReadout};
pub use view::{DrawnFrames, MoleculeView};

use bevy::ecs::query::QueryItem;
use bevy::prelude::*;
use bevy::render::RenderApp;
use bevy::render::extract_component::{ExtractComponent, ExtractComponentPlugin};
use bevy::render::sync_component::SyncComponent;

// Render-world cleanup, declared: taking `MoleculeView` off a camera takes off what the shared
// drawing and the direct passes prepared for its view; taking `DepthOfFieldSettings` off takes
// off each mode's per-view state. (A mode switch with the settings kept is each mode's own
// prepare system's to clean.)
impl SyncComponent for MoleculeView {
    type Target = (MoleculeView, draw::views::AtomView, coverage::SharpPasses);
}

impl SyncComponent for DepthOfFieldSettings {
    type Target =
        (DepthOfFieldSettings, reference::ReferenceAccumulation, reference::ReferencePasses, lens_mask::LensMask);
}

/// `ExtractComponent` for a component copied into the render world as it is, for those whose
/// sync target is declared above (the derive would declare the component alone).
macro_rules! extract_as_is {
    ($($component:ty),*) => {$(
        impl ExtractComponent for $component {
            type QueryData = &'static Self;
            type QueryFilter = ();
            type Out = Self;

            fn extract_component(component: QueryItem<'_, '_, Self::QueryData>) -> Option<Self> {
                Some(*component)
            }
        }
    )*};
}

extract_as_is!(MoleculeView, DepthOfFieldSettings);

/// Our renderer: the shared atom drawing and every depth-of-field mode's plugin.
pub struct MoleculeRenderPlugin;

impl Plugin for MoleculeRenderPlugin {
    fn build(&self, app: &mut App) {
        shaders::register_shaders(app);
        let drawn = DrawnFrames::default();
        app.add_plugins((
            ExtractComponentPlugin::<MoleculeView>::default(),
            ExtractComponentPlugin::<DepthOfFieldSettings>::default(),
            ExtractComponentPlugin::<PixelJitter>::default(),
        ))
        .insert_resource(drawn.clone());
        if let Some(render_app) = app.get_sub_app_mut(RenderApp) {
            render_app.insert_resource(drawn);
        }
        // The shared drawing first, then one plugin per mode, and reading views back.
        app.add_plugins((
            draw::DrawPlugin,
            coverage::CoveragePlugin,
            reference::ReferencePlugin,
            lens_mask::LensMaskPlugin,
            bevy_blur::BevyBlurPlugin,
            capture::CapturePlugin,
        ));
    }
}
