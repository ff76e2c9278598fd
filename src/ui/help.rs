//! The shortcuts window (from the table in `interact::commands`) and the tooltip of the atom
//! under the cursor.

use super::HelpVisible;
use crate::interact::{HoveredAtom, MOUSE_CONTROLS, SHORTCUTS, ViewerCommand};
use crate::scene::Molecule;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

pub fn toggle_help(mut requests: MessageReader<ViewerCommand>, mut help: ResMut<HelpVisible>) {
    for _ in requests.read().filter(|c| **c == ViewerCommand::ToggleHelp) {
        help.0 = !help.0;
    }
}

pub fn help_window(mut contexts: EguiContexts, mut help: ResMut<HelpVisible>) -> Result {
    if !help.0 {
        return Ok(());
    }
    let ctx = contexts.ctx_mut()?;
    let mut open = true;
    egui::Window::new("shortcuts").open(&mut open).anchor(egui::Align2::RIGHT_TOP, [-8.0, 8.0]).resizable(false).show(
        ctx,
        |ui| {
            egui::Grid::new("shortcut_grid").striped(true).show(ui, |ui| {
                for (_, key, _, action) in SHORTCUTS {
                    ui.strong(*key);
                    ui.label(*action);
                    ui.end_row();
                }
                for (input, action) in MOUSE_CONTROLS {
                    ui.strong(*input);
                    ui.label(*action);
                    ui.end_row();
                }
            });
        },
    );
    if !open {
        help.0 = false;
    }
    Ok(())
}

/// Chain, residue, atom and element of the atom under the cursor, next to the cursor.
pub fn atom_tooltip(mut contexts: EguiContexts, hovered: Res<HoveredAtom>, molecule: Option<Res<Molecule>>) -> Result {
    let (Some(atom), Some(molecule)) = (hovered.0, molecule) else { return Ok(()) };
    let ctx = contexts.ctx_mut()?;
    let Some(pointer) = ctx.pointer_hover_pos() else { return Ok(()) };
    let structure = &molecule.structure;
    let Some(atom) = structure.atoms.get(atom as usize) else { return Ok(()) };
    let residue = structure.residue_of(atom);
    let chain = crate::selection::chain_label(structure.chain_of(residue));
    let code = residue.insertion_code.map(String::from).unwrap_or_default();
    egui::Area::new(egui::Id::new("atom_tooltip"))
        .order(egui::Order::Tooltip)
        .fixed_pos(pointer + egui::vec2(16.0, 16.0))
        .interactable(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.strong(format!("{} {}{code}", residue.name, residue.number));
                ui.label(format!("{chain} · atom {} · {}", atom.name, atom.element.symbol()));
            });
        });
    Ok(())
}
