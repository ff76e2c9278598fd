//! egui panels. They read state and change settings resources or send messages; nothing else.

mod panel;

use bevy::prelude::*;
use bevy_egui::EguiPrimaryContextPass;
use std::path::PathBuf;

/// Asks the app to open a structure file (from the panel or a file dropped on the window).
#[derive(Message, Clone, Debug)]
pub struct OpenFile(pub PathBuf);

pub struct UiPlugin;

impl Plugin for UiPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<OpenFile>()
            .init_resource::<panel::PanelState>()
            .add_systems(EguiPrimaryContextPass, panel::side_panel);
    }
}
