//! Selecting atoms in the panel: a text field in VMD's selection language (A:42, `protein and
//! name CA`, `within 5 of resname HEM`), and a list of every residue per chain to click (shift
//! + click adds or removes one).

use super::theme::ERROR_COLOR;
use crate::focus::SelectedAtoms;
use crate::interact::ViewerCommand;
use crate::selection::{Selection, describe};
use crate::structure::Structure;
use bevy::prelude::*;
use bevy_egui::egui;

#[derive(Default)]
pub struct SelectionField {
    text: String,
    error: Option<String>,
    /// The selection the text was last written from, so that picks elsewhere show up in the
    /// field without overwriting what the user is typing.
    shown: Option<SelectedAtoms>,
}

pub fn selection_section(
    ui: &mut egui::Ui,
    field: &mut SelectionField,
    structure: &Structure,
    selected: &mut ResMut<SelectedAtoms>,
    commands: &mut MessageWriter<ViewerCommand>,
) {
    if field.shown.as_ref() != Some(&**selected) {
        if selected.selection.is_some() || selected.residues.is_empty() {
            field.text = selected.selection.as_ref().map(Selection::to_string).unwrap_or_default();
        }
        field.error = None;
        field.shown = Some((**selected).clone());
    }
    let edit = ui.add(
        egui::TextEdit::singleline(&mut field.text)
            .hint_text("select: A:42, protein and name CA, within 5 of resname HEM")
            .desired_width(230.0),
    );
    if edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
        let text = field.text.trim();
        let parsed = if text.is_empty() {
            Ok(SelectedAtoms::default())
        } else {
            text.parse::<Selection>().and_then(|s| SelectedAtoms::typed(structure, s))
        };
        match parsed {
            Ok(selection) => **selected = selection,
            Err(e) => field.error = Some(e.to_string()),
        }
    }
    if let Some(error) = &field.error {
        ui.colored_label(ERROR_COLOR, error);
    } else {
        ui.small(summary(structure, selected));
    }
    ui.horizontal(|ui| {
        if ui.button("frame (F)").clicked() {
            commands.write(ViewerCommand::FrameSelection);
        }
        if ui.button("clear (Esc)").clicked() {
            commands.write(ViewerCommand::ClearSelection);
        }
        if ui.button("◀ (P)").clicked() {
            commands.write(ViewerCommand::PreviousResidue);
        }
        if ui.button("▶ (N)").clicked() {
            commands.write(ViewerCommand::NextResidue);
        }
    });
    ui.collapsing("residues", |ui| residue_list(ui, structure, selected));
}

fn summary(structure: &Structure, selected: &SelectedAtoms) -> String {
    let atoms = selected.atoms.len();
    match (&selected.selection, &selected.residues[..]) {
        (_, []) => "nothing selected: click an atom".into(),
        (_, [one]) => format!("selected {} ({atoms} atoms)", describe(structure, &structure.residues[*one as usize])),
        (Some(selection), many) => format!("selected {selection}: {atoms} atoms in {} residues", many.len()),
        (None, many) => format!("{atoms} atoms in {} residues selected", many.len()),
    }
}

/// One collapsible, virtualised list per chain: a million-atom system lists fast.
fn residue_list(ui: &mut egui::Ui, structure: &Structure, selected: &mut ResMut<SelectedAtoms>) {
    let row_height = ui.text_style_height(&egui::TextStyle::Body);
    let shift = ui.input(|i| i.modifiers.shift);
    for (c, chain) in structure.chains.iter().enumerate() {
        let name = crate::selection::chain_label(chain);
        let count = chain.residues.len();
        egui::CollapsingHeader::new(format!("{name} ({count} residues)")).id_salt(("chain", c)).show(ui, |ui| {
            egui::ScrollArea::vertical().id_salt(("residues", c)).max_height(200.0).show_rows(
                ui,
                row_height,
                count,
                |ui, rows| {
                    for r in rows.map(|i| chain.residues.start + i as u32) {
                        let residue = &structure.residues[r as usize];
                        let label = format!("{} {}", residue.name, residue.number);
                        if ui.selectable_label(selected.contains(r), label).clicked() {
                            **selected =
                                if shift { selected.toggled(structure, r) } else { SelectedAtoms::only(structure, r) };
                        }
                    }
                },
            );
        });
    }
}
