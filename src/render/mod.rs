//! Rendering: atom entities are extracted into GPU buffers and drawn by our own passes in
//! Bevy's `Core3d` schedule. One room per mode, each its own plugin, meeting only in the shared
//! drawing (`draw`: atom buffers, draw order, the primitive pipeline and layouts, the views'
//! cameras) and the shared view components (`MoleculeView`, `DepthOfFieldSettings`,
//! `PixelJitter`): `coverage` (the sharp pass and coverage depth of field), `reference`,
//! `lens_mask`, and Bevy's image-based depth of field, the baseline (`bevy_blur`); `dof` holds
//! the settings they all read; `capture` reads views back to the CPU. A new mode is a new folder
//! and one line in the plugin list below: it declares its own per-view state's cleanup
//! (`view::remove_with`), its GPU layouts and its shaders. `gpu_types` holds the layouts the
//! rooms share, `shaders` the shared WGSL libraries and the constants handed to every shader.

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
pub mod sharp;
pub mod view;

pub use crate::optics::DofMode;
pub use capture::LensMaskStats;
pub use capture::{CaptureView, FrameCapture, WaitForGpuEachFrame};
pub use dof::{DepthOfFieldSettings, PixelJitter};
pub use gpu_types::Shading;
pub use lens_mask::{LensMaskBudget, LensMaskReadout};
pub use view::{DrawnFrames, MoleculeView};

use bevy::prelude::*;
use bevy::render::RenderApp;
use bevy::render::extract_component::ExtractComponentPlugin;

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
            sharp::SharpPlugin,
            coverage::CoveragePlugin,
            reference::ReferencePlugin,
            lens_mask::LensMaskPlugin,
            bevy_blur::BevyBlurPlugin,
            capture::CapturePlugin,
        ));
    }
}
