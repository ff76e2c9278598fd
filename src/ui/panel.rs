//! The control window: what is loaded, how it is drawn, how fast.

use super::OpenFile;
use crate::focus::{Autofocus, FocusPoint, SelectedResidues};
use crate::render::{DepthOfFieldSettings, DofMode, MoleculeView, Shading};
use crate::scene::{ColorScheme, Coloring, LoadProblem, Molecule, RadiusScale};
use crate::selection::Selection;
use crate::structure::Structure;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

#[derive(Resource, Default)]
pub struct PanelState {
    path: String,
    selection: String,
    selection_error: Option<String>,
    /// Exponentially smoothed frame time in ms.
    frame_ms: f32,
}

#[allow(clippy::too_many_arguments)]
pub fn side_panel(
    mut contexts: EguiContexts,
    mut state: ResMut<PanelState>,
    molecule: Option<Res<Molecule>>,
    problem: Res<LoadProblem>,
    mut coloring: ResMut<Coloring>,
    mut radius_scale: ResMut<RadiusScale>,
    mut views: Query<(&mut MoleculeView, Option<&mut DepthOfFieldSettings>, Option<&mut Autofocus>, &Projection)>,
    mut selected: ResMut<SelectedResidues>,
    mut open: MessageWriter<OpenFile>,
    time: Res<Time>,
) -> Result {
    let dt_ms = time.delta_secs() * 1000.0;
    state.frame_ms = if state.frame_ms == 0.0 { dt_ms } else { state.frame_ms * 0.95 + dt_ms * 0.05 };
    let ctx = contexts.ctx_mut()?;
    egui::Window::new("molfocus")
        .anchor(egui::Align2::LEFT_TOP, [8.0, 8.0])
        .resizable(false)
        .default_width(240.0)
        .show(ctx, |ui| {
            match &molecule {
                Some(m) => {
                    let s = &m.structure;
                    ui.label(egui::RichText::new(&m.name).strong());
                    ui.label(format!(
                        "{} atoms · {} residues · {} chains",
                        s.atoms.len(),
                        s.residues.len(),
                        s.chains.len()
                    ));
                    if s.model_count > 1 {
                        ui.label(format!("{} models (showing model 1)", s.model_count));
                    }
                    if !m.warnings.is_empty() {
                        ui.collapsing(format!("{} warning(s)", m.warnings.len()), |ui| {
                            for w in &m.warnings {
                                ui.label(w);
                            }
                        });
                    }
                }
                None => {
                    ui.label("no structure loaded");
                }
            }
            if let Some(error) = &problem.0 {
                ui.colored_label(egui::Color32::from_rgb(255, 110, 100), error);
            }
            ui.horizontal(|ui| {
                let field = ui.add(
                    egui::TextEdit::singleline(&mut state.path).hint_text("path/to/file.pdb").desired_width(150.0),
                );
                let submitted = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                if (ui.button("Open").clicked() || submitted) && !state.path.trim().is_empty() {
                    open.write(OpenFile(state.path.trim().into()));
                }
            });
            ui.small("or drop a file on the window");
            ui.separator();

            let mut scheme = coloring.0;
            egui::ComboBox::from_label("colour").selected_text(scheme.label()).show_ui(ui, |ui| {
                for (name, value) in ColorScheme::NAMED {
                    ui.selectable_value(&mut scheme, value, name);
                }
            });
            if scheme != coloring.0 {
                coloring.0 = scheme;
            }
            if let Some(m) = &molecule {
                selection_field(ui, &mut state, &m.structure, &mut selected);
            }
            for (mut view, dof, autofocus, projection) in &mut views {
                let mut shading = view.shading;
                ui.horizontal(|ui| {
                    ui.label("shading");
                    ui.selectable_value(&mut shading, Shading::Lit, "lit");
                    ui.selectable_value(&mut shading, Shading::Flat, "flat");
                });
                if shading != view.shading {
                    view.shading = shading;
                }
                if let (Some(mut dof), Projection::Perspective(p)) = (dof, projection) {
                    ui.separator();
                    let manual = lens_controls(ui, &mut dof, p.fov.to_degrees());
                    if let Some(mut autofocus) = autofocus {
                        autofocus_controls(ui, &mut autofocus, manual);
                    }
                }
            }
            let mut scale = radius_scale.0;
            ui.add(egui::Slider::new(&mut scale, 0.2..=1.5).text("radius × vdW"));
            if scale != radius_scale.0 {
                radius_scale.0 = scale;
            }
            ui.separator();
            ui.label(format!("frame {:.1} ms ({:.0} fps)", state.frame_ms, 1000.0 / state.frame_ms.max(0.001)));
            ui.collapsing("controls", |ui| {
                ui.label("left drag: rotate\nright / middle / shift+left drag: pan\nwheel: zoom\nR: reset view\nclick an atom: focus on it");
            });
        });
    Ok(())
}

/// Depth-of-field mode and lens. Changes are written only when a value really changed, so
/// that the reference keeps accumulating while nothing moves. Returns whether the user moved
/// the focus by hand.
fn lens_controls(ui: &mut egui::Ui, dof: &mut Mut<DepthOfFieldSettings>, fov_y_degrees: f32) -> bool {
    let mut edited = **dof;
    egui::ComboBox::from_label("depth of field").selected_text(edited.mode.name()).show_ui(ui, |ui| {
        for (name, mode) in DofMode::ALL {
            ui.selectable_value(&mut edited.mode, mode, name);
        }
    });
    let far = (edited.lens.focus_distance * 2.0).max(50.0);
    let manual = ui.add(egui::Slider::new(&mut edited.lens.focus_distance, 1.0..=far).text("focus Å")).changed();
    ui.add(egui::Slider::new(&mut edited.lens.aperture_radius, 0.0..=60.0).text("aperture Å"));
    if edited.lens.aperture_radius > 0.0 {
        ui.label(format!("f/{:.2} (35 mm equivalent, 1 Å = 1 mm)", edited.lens.f_number(fov_y_degrees)));
    }
    if edited.mode == DofMode::Reference {
        ui.add(egui::Slider::new(&mut edited.samples, 16..=1024).logarithmic(true).text("lens samples"));
        ui.small("refines while the view stands still");
    }
    if edited != **dof {
        **dof = edited;
    }
    manual
}

/// Autofocus on the selection; moving the focus by hand switches it off.
fn autofocus_controls(ui: &mut egui::Ui, autofocus: &mut Mut<Autofocus>, manual_focus: bool) {
    let mut edited = **autofocus;
    if manual_focus {
        edited.enabled = false;
    }
    ui.checkbox(&mut edited.enabled, "autofocus on the selection");
    ui.horizontal(|ui| {
        ui.selectable_value(&mut edited.point, FocusPoint::Centroid, "centroid");
        ui.selectable_value(&mut edited.point, FocusPoint::NearestSurface, "nearest surface");
    });
    ui.add(egui::Slider::new(&mut edited.pull_duration, 0.0..=3.0).text("focus pull s"));
    let changed = (edited.enabled, edited.point, edited.pull_duration)
        != (autofocus.enabled, autofocus.point, autofocus.pull_duration);
    if changed {
        **autofocus = edited;
    }
}

/// A text field for residue selections (A:42, 40-50, resname HEM, chain B).
fn selection_field(ui: &mut egui::Ui, state: &mut PanelState, structure: &Structure, selected: &mut SelectedResidues) {
    ui.horizontal(|ui| {
        let field = ui.add(
            egui::TextEdit::singleline(&mut state.selection)
                .hint_text("select: A:42, 40-50, resname HEM")
                .desired_width(190.0),
        );
        if field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
            let text = state.selection.trim();
            let parsed = if text.is_empty() {
                Ok((None, Vec::new()))
            } else {
                text.parse::<Selection>().and_then(|s| s.residues(structure).map(|r| (Some(s), r)))
            };
            match parsed {
                Ok((selection, residues)) => {
                    *selected = SelectedResidues { selection, residues };
                    state.selection_error = None;
                }
                Err(e) => state.selection_error = Some(e.to_string()),
            }
        }
    });
    if let Some(error) = &state.selection_error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 100), error);
    } else if let Some(selection) = &selected.selection {
        ui.small(format!("selected {selection}: {} residue(s)", selected.residues.len()));
    }
}
