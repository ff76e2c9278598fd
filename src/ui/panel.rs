//! The control window: what is loaded, how it is drawn, how fast.

use super::OpenFile;
use crate::render::{DepthOfFieldSettings, DofMode, MoleculeView, Shading};
use crate::scene::{ColorScheme, Coloring, LoadProblem, Molecule, RadiusScale};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

#[derive(Resource, Default)]
pub struct PanelState {
    path: String,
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
    mut views: Query<(&mut MoleculeView, Option<&mut DepthOfFieldSettings>, &Projection)>,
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
            for (mut view, dof, projection) in &mut views {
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
                    lens_controls(ui, &mut dof, p.fov.to_degrees());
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
/// that the reference keeps accumulating while nothing moves.
fn lens_controls(ui: &mut egui::Ui, dof: &mut Mut<DepthOfFieldSettings>, fov_y_degrees: f32) {
    let mut edited = **dof;
    egui::ComboBox::from_label("depth of field").selected_text(edited.mode.name()).show_ui(ui, |ui| {
        for (name, mode) in DofMode::ALL {
            ui.selectable_value(&mut edited.mode, mode, name);
        }
    });
    let far = (edited.lens.focus_distance * 2.0).max(50.0);
    ui.add(egui::Slider::new(&mut edited.lens.focus_distance, 1.0..=far).text("focus Å"));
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
}
