//! Picking by the scene's exact ray cast ([`PickTargets`]: the atoms, bonds and cartoon as
//! drawn, the nearest hit winning, no mesh colliders). The atom under
//! the cursor is the hovered atom (the panel shows its tooltip); a click selects its residue,
//! shift + click adds or removes one, a click on the background clears the selection,
//! ctrl + click puts the focal plane on the atom's surface by hand, and ctrl + shift + click on
//! two atoms measures the distance between them.

use crate::focus::{Autofocus, SelectedAtoms};
use crate::render::DepthOfFieldSettings;
use crate::scene::ray_cast::PickTargets;
use crate::scene::{AtomRevision, Molecule, PendingDistance, SceneAnnotations};
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::input::EguiWantsInput;

/// The atom under the cursor (structure index), if any.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct HoveredAtom(pub Option<u32>);

/// Pixels the mouse may move between press and release for the release to count as a click.
const CLICK_SLOP: f32 = 4.0;

fn cursor_over_scene(
    windows: &Query<&Window, With<PrimaryWindow>>,
    egui: &Option<Res<EguiWantsInput>>,
) -> Option<Vec2> {
    let cursor = windows.single().ok()?.cursor_position()?;
    (!egui.as_ref().is_some_and(|e| e.wants_any_pointer_input())).then_some(cursor)
}

/// What the last hover test saw, so that a still cursor over a still scene costs nothing, and
/// when it ran.
#[derive(Default, PartialEq)]
pub struct HoverInputs(Option<(Vec2, GlobalTransform, AtomRevision)>, f32);

/// Atoms moving under a still cursor (a playing trajectory) are tested at most this often, s:
/// a test looks at every atom.
const MOVING_ATOMS_HOVER_INTERVAL: f32 = 0.1;

/// Finds the atom under the pointer (ray cast against the spheres) for the tooltip.
pub fn hover_atoms(
    time: Res<Time>,
    windows: Query<&Window, With<PrimaryWindow>>,
    egui: Option<Res<EguiWantsInput>>,
    cameras: Query<(&Camera, &GlobalTransform), With<DepthOfFieldSettings>>,
    targets: PickTargets,
    revision: Res<AtomRevision>,
    mut hovered: ResMut<HoveredAtom>,
    mut last: Local<HoverInputs>,
) {
    let Some((camera, transform)) = cameras.iter().next() else { return };
    let cursor = cursor_over_scene(&windows, &egui);
    let inputs = cursor.map(|c| (c, *transform, *revision));
    let now = time.elapsed_secs();
    let only_atoms_moved = matches!((inputs, last.0), (Some((c, t, _)), Some((lc, lt, _))) if c == lc && t == lt);
    if inputs == last.0 || (only_atoms_moved && now - last.1 < MOVING_ATOMS_HOVER_INTERVAL) {
        return;
    }
    let atom = cursor.and_then(|c| targets.atom_at(camera, transform, c)).map(|(atom, _)| atom);
    *last = HoverInputs(inputs, now);
    if hovered.0 != atom {
        hovered.0 = atom;
    }
}

/// A click (not a drag) on an atom selects its residue (shift: adds or removes it; ctrl:
/// puts the focus on the point clicked instead); on the background it clears the selection.
pub fn pick_on_click(
    buttons: Res<ButtonInput<MouseButton>>,
    keys: Res<ButtonInput<KeyCode>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    egui: Option<Res<EguiWantsInput>>,
    molecule: Option<Res<Molecule>>,
    targets: PickTargets,
    mut selected: ResMut<SelectedAtoms>,
    (mut pending, mut annotations): (ResMut<PendingDistance>, ResMut<SceneAnnotations>),
    mut cameras: Query<(&Camera, &GlobalTransform, &mut DepthOfFieldSettings, Option<&mut Autofocus>)>,
    mut pressed_at: Local<Option<Vec2>>,
) {
    let Some(cursor) = cursor_over_scene(&windows, &egui) else {
        *pressed_at = None;
        return;
    };
    if buttons.just_pressed(MouseButton::Left) {
        *pressed_at = Some(cursor);
    }
    if !buttons.just_released(MouseButton::Left) {
        return;
    }
    // A drag that rotated the view is not a click.
    let Some(start) = pressed_at.take().filter(|s| s.distance(cursor) <= CLICK_SLOP) else { return };
    let Some(molecule) = molecule else { return };
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    let Some((camera, transform, mut dof, autofocus)) = cameras.iter_mut().next() else { return };
    let hit = targets.atom_at(camera, transform, start);
    match hit {
        Some((atom, _)) if ctrl && shift => pending.click(atom, &mut annotations.0),
        Some((_, point)) if ctrl => {
            dof.lens.focus_distance = transform.forward().dot(point - transform.translation()).max(0.01);
            // Manual focus wins until autofocus is switched back on.
            if let Some(mut autofocus) = autofocus {
                autofocus.enabled = false;
            }
        }
        Some((atom, _)) => {
            let structure = &molecule.structure;
            let residue = structure.atoms[atom as usize].residue;
            *selected =
                if shift { selected.toggled(structure, residue) } else { SelectedAtoms::only(structure, residue) };
        }
        None if ctrl && shift => pending.0 = None,
        None if !shift && !ctrl && !selected.residues.is_empty() => *selected = SelectedAtoms::default(),
        None => {}
    }
}
