//! Input in the window: camera control, picking atoms, keyboard shortcuts.

pub mod commands;
pub mod orbit;
pub mod picking;
pub mod view_area;

pub use commands::{MOUSE_CONTROLS, SHORTCUTS, ViewerCommand};
pub use orbit::{OrbitCamera, OrbitPlugin};
pub use picking::HoveredAtom;
pub use view_area::ViewInset;

use bevy::prelude::*;

/// Everything the window adds for input: orbiting, picking and shortcuts.
pub struct InteractPlugin;

impl Plugin for InteractPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<ViewerCommand>()
            .add_plugins(OrbitPlugin)
            .init_resource::<HoveredAtom>()
            .init_resource::<ViewInset>()
            .add_systems(Update, view_area::fit_cameras_to_view_area)
            .add_systems(
                Update,
                (
                    commands::keyboard_shortcuts,
                    (commands::apply_lens_commands, commands::apply_selection_commands),
                    picking::hover_atoms,
                    picking::pick_on_click,
                )
                    .chain(),
            );
    }
}
