//! What the viewer can be told to do from the keyboard or a panel button: one message type,
//! one table of shortcuts (which the help panel shows), and the systems that carry the lens and
//! selection commands out (the camera ones are in `orbit`, the help panel's in `ui`).

use crate::focus::{Autofocus, SelectedAtoms};
use crate::render::{DepthOfFieldSettings, DofMode, MoleculeView};
use crate::scene::Molecule;
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

/// What the user asked for by key or button, handled by the room it concerns.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewerCommand {
    /// Back to the view that frames the molecule.
    ResetView,
    /// Fly the camera to frame the selection.
    FrameSelection,
    /// Depth of field off, or back to the mode it had.
    ToggleDepthOfField,
    /// Autofocus on or off.
    ToggleAutofocus,
    /// The focal-plane overlay on or off.
    ToggleFocalPlane,
    /// Select the next residue.
    NextResidue,
    /// Select the previous residue.
    PreviousResidue,
    /// Select nothing.
    ClearSelection,
    /// Show or hide the shortcut help.
    ToggleHelp,
    /// Play or pause the trajectory.
    PlayPause,
    /// One trajectory frame on (pauses).
    StepForward,
    /// One trajectory frame back (pauses).
    StepBack,
    /// To the first trajectory frame.
    FirstFrame,
    /// To the last trajectory frame.
    LastFrame,
    /// Take the view as a movie keyframe.
    AddKeyframe,
}

/// Keys, the label the help panel shows for them, and what they do.
pub const SHORTCUTS: &[(&[KeyCode], &str, ViewerCommand, &str)] = &[
    (&[KeyCode::KeyR], "R", ViewerCommand::ResetView, "reset the view"),
    (&[KeyCode::KeyF], "F", ViewerCommand::FrameSelection, "frame the selection (everything if none) and focus it"),
    (&[KeyCode::KeyD], "D", ViewerCommand::ToggleDepthOfField, "depth of field on / off"),
    (
        &[KeyCode::KeyA],
        "A",
        ViewerCommand::ToggleAutofocus,
        "autofocus (the selection, else the molecule's centre) on / off",
    ),
    (&[KeyCode::KeyO], "O", ViewerCommand::ToggleFocalPlane, "focal-plane overlay on / off"),
    (&[KeyCode::KeyN, KeyCode::BracketRight], "N or ]", ViewerCommand::NextResidue, "select the next residue"),
    (&[KeyCode::KeyP, KeyCode::BracketLeft], "P or [", ViewerCommand::PreviousResidue, "select the previous residue"),
    (&[KeyCode::Escape], "Esc", ViewerCommand::ClearSelection, "clear the selection"),
    (&[KeyCode::Space], "Space", ViewerCommand::PlayPause, "play / pause the trajectory"),
    (&[KeyCode::ArrowRight, KeyCode::Period], "→ or .", ViewerCommand::StepForward, "next trajectory frame"),
    (&[KeyCode::ArrowLeft, KeyCode::Comma], "← or ,", ViewerCommand::StepBack, "previous trajectory frame"),
    (&[KeyCode::Home], "Home", ViewerCommand::FirstFrame, "first trajectory frame"),
    (&[KeyCode::End], "End", ViewerCommand::LastFrame, "last trajectory frame"),
    (&[KeyCode::KeyK], "K", ViewerCommand::AddKeyframe, "add a movie keyframe from the current view"),
    (&[KeyCode::KeyH, KeyCode::F1], "H or F1", ViewerCommand::ToggleHelp, "show / hide this help"),
];

/// The mouse, for the help panel.
pub const MOUSE_CONTROLS: &[(&str, &str)] = &[
    ("left drag", "rotate"),
    ("right / middle drag, shift + left drag", "pan"),
    ("wheel", "zoom"),
    ("ctrl + wheel", "move the focal plane (autofocus off)"),
    ("click an atom", "select its residue; the focus pulls to it"),
    ("shift + click", "add or remove a residue"),
    ("ctrl + click", "focus on that atom's surface (autofocus off)"),
    ("ctrl + shift + click two atoms", "measure their distance (listed in the panel)"),
    ("click the background", "clear the selection"),
];

/// Turns key presses into [`ViewerCommand`]s (not while a text field has the keyboard).
pub fn keyboard_shortcuts(
    keys: Res<ButtonInput<KeyCode>>,
    egui: Option<Res<EguiWantsInput>>,
    mut commands: MessageWriter<ViewerCommand>,
) {
    // Typing in a text field is not a shortcut; nor is ctrl + key.
    let modified = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight, KeyCode::AltLeft, KeyCode::AltRight]);
    if egui.is_some_and(|e| e.wants_any_keyboard_input()) || modified {
        return;
    }
    for (codes, _, command, _) in SHORTCUTS {
        if keys.any_just_pressed(codes.iter().copied()) {
            commands.write(*command);
        }
    }
}

/// The mode depth of field comes back in when toggled on.
pub struct LastDofMode(DofMode);

impl Default for LastDofMode {
    fn default() -> Self {
        Self(DofMode::Coverage)
    }
}

/// Applies the commands that change the lens (depth of field, autofocus, focal plane).
pub fn apply_lens_commands(
    mut requests: MessageReader<ViewerCommand>,
    mut cameras: Query<(&mut MoleculeView, Option<&mut DepthOfFieldSettings>, Option<&mut Autofocus>)>,
    mut last_mode: Local<LastDofMode>,
) {
    for request in requests.read() {
        for (mut view, dof, autofocus) in &mut cameras {
            match (request, dof, autofocus) {
                (ViewerCommand::ToggleDepthOfField, Some(mut dof), _) => {
                    dof.mode = if dof.mode == DofMode::Off {
                        last_mode.0
                    } else {
                        last_mode.0 = dof.mode;
                        DofMode::Off
                    };
                }
                (ViewerCommand::ToggleAutofocus, _, Some(mut autofocus)) => autofocus.enabled = !autofocus.enabled,
                (ViewerCommand::ToggleFocalPlane, _, _) => view.show_focal_plane = !view.show_focal_plane,
                _ => {}
            }
        }
    }
}

/// Applies the commands that change the selection.
pub fn apply_selection_commands(
    mut requests: MessageReader<ViewerCommand>,
    molecule: Option<Res<Molecule>>,
    mut selected: ResMut<SelectedAtoms>,
) {
    let Some(molecule) = molecule else { return };
    for request in requests.read() {
        let step = match request {
            ViewerCommand::NextResidue => 1,
            ViewerCommand::PreviousResidue => -1,
            ViewerCommand::ClearSelection => {
                *selected = SelectedAtoms::default();
                continue;
            }
            _ => continue,
        };
        if let Some(stepped) = selected.stepped(&molecule.structure, step) {
            *selected = stepped;
        }
    }
}
