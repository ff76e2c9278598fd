//! egui panels. They read state and change settings resources or send messages; nothing else.

mod annotations;
mod help;
mod lens;
mod movie;
mod panel;
mod playback;
mod residues;
mod theme;

use bevy::prelude::*;
use bevy_egui::EguiPrimaryContextPass;
use std::path::PathBuf;

/// Asks the app to open a structure file (from the panel or a file dropped on the window).
#[derive(Message, Clone, Debug)]
pub struct OpenFile(pub PathBuf);

/// Whether the panel is put away (a screenshot of the 3D view alone): the view is then the
/// whole window.
#[derive(Resource, Default)]
pub struct PanelHidden(pub bool);

/// Whether the shortcuts window is open.
#[derive(Resource, Default)]
pub struct HelpVisible(pub bool);

/// The egui panel, tooltips, help and the load-problem banner.
pub struct UiPlugin;

impl Plugin for UiPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<OpenFile>()
            .init_resource::<panel::PanelState>()
            .init_resource::<HelpVisible>()
            .init_resource::<PanelHidden>()
            .add_systems(Update, help::toggle_help)
            .add_systems(
                EguiPrimaryContextPass,
                (annotations::draw_scene_annotations, panel::side_panel, help::help_window, help::atom_tooltip).chain(),
            );
    }
}
