//! The control window: what is loaded, how it is drawn, the selection, the lens, how fast.

use super::annotations::{self, AnnotationControls};
use super::theme::ERROR_COLOR;
use super::{HelpVisible, OpenFile, PanelHidden, lens, movie, playback, residues};
use crate::focus::{Autofocus, SelectedAtoms};
use crate::interact::{ViewInset, ViewerCommand};
use crate::movie::preview::MovieDraft;
use crate::occlusion::MAX_RADIUS_ANGSTROM;
use crate::optics::Outline;
use crate::pbc::PbcMode;
use crate::playback::{OpeningTrajectory, Playback};
use crate::render::{DepthOfFieldSettings, DofMode, LensMaskReadout, MoleculeView, Shading};
use crate::representation::style::Style;
use crate::scene::{
    AmbientOcclusion, AtomBounds, ColorScheme, Coloring, LoadProblem, Molecule, MoleculeStyle, PbcChoice,
    SecondaryPerFrame,
};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

#[derive(Resource, Default)]
pub struct PanelState {
    path: String,
    pub(super) selection: residues::SelectionField,
    /// Exponentially smoothed frame time in ms.
    frame_ms: f32,
}

type ViewControls<'a> = (
    &'a mut MoleculeView,
    Option<&'a mut DepthOfFieldSettings>,
    Option<&'a mut Autofocus>,
    &'a Projection,
    &'a Camera,
    &'a GlobalTransform,
    Option<&'a LensMaskReadout>,
);

pub fn side_panel(
    mut contexts: EguiContexts,
    mut state: ResMut<PanelState>,
    molecule: Option<Res<Molecule>>,
    problem: Res<LoadProblem>,
    (mut coloring, mut style, mut occlusion, mut per_frame, mut pbc, mut inset): (
        ResMut<Coloring>,
        ResMut<MoleculeStyle>,
        ResMut<AmbientOcclusion>,
        ResMut<SecondaryPerFrame>,
        ResMut<PbcChoice>,
        ResMut<ViewInset>,
    ),
    mut views: Query<ViewControls>,
    mut selected: ResMut<SelectedAtoms>,
    mut open: MessageWriter<OpenFile>,
    mut commands: MessageWriter<ViewerCommand>,
    help: Res<HelpVisible>,
    mut trajectory: Option<ResMut<Playback>>,
    opening: Option<Res<OpeningTrajectory>>,
    bounds: Res<AtomBounds>,
    mut draft: ResMut<MovieDraft>,
    time: Res<Time>,
    (mut annotation_controls, hidden): (AnnotationControls, Res<PanelHidden>),
) -> Result {
    if hidden.0 {
        inset.set_if_neq(ViewInset { left: 0.0, measured: true });
        return Ok(());
    }
    let dt_ms = time.delta_secs() * 1000.0;
    state.frame_ms = if state.frame_ms == 0.0 { dt_ms } else { state.frame_ms * 0.95 + dt_ms * 0.05 };
    let ctx = contexts.ctx_mut()?;
    // Room for the panel's content below its title bar, within the window.
    let height = ctx.content_rect().height() - 2.0 * PANEL_MARGIN - PANEL_TITLE_HEIGHT;
    let shown = egui::Window::new("molfocus")
        .anchor(egui::Align2::LEFT_TOP, [PANEL_MARGIN, PANEL_MARGIN])
        .resizable(false)
        .fixed_size([PANEL_WIDTH, height])
        // Taller than the window, the panel scrolls.
        .vscroll(true)
        .show(ctx, |ui| {
            file_section(ui, &mut state, molecule.as_deref(), &problem, &mut open);
            if let Some(m) = molecule.as_deref().filter(|m| m.structure.cell.is_some()) {
                pbc_controls(ui, &mut pbc, m);
            }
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
            style_controls(ui, &mut style, &selected, molecule.as_deref());
            occlusion_controls(ui, &mut occlusion);
            if let Some(playback) = trajectory.as_mut() {
                ui.separator();
                playback::playback_section(ui, playback, &mut commands);
                let mut on = per_frame.0;
                ui.checkbox(&mut on, "secondary structure per frame")
                    .on_hover_text("DSSP afresh for every frame: the cartoon and the ss colours follow it");
                if on != per_frame.0 {
                    per_frame.0 = on;
                }
            } else if opening.is_some() {
                ui.separator();
                ui.label("opening the trajectory…");
            }
            if let Some(m) = &molecule {
                ui.separator();
                residues::selection_section(ui, &mut state.selection, &m.structure, &mut selected, &mut commands);
                annotations::annotations_section(ui, &mut annotation_controls, m, &selected);
            }
            for (mut view, dof, autofocus, projection, camera, transform, readout) in &mut views {
                ui.separator();
                let mut shading = view.shading;
                ui.horizontal(|ui| {
                    ui.label("shading");
                    ui.selectable_value(&mut shading, Shading::Lit, "lit");
                    ui.selectable_value(&mut shading, Shading::Flat, "flat");
                });
                if shading != view.shading {
                    view.shading = shading;
                }
                let mut outlined = view.outline.is_some();
                ui.checkbox(&mut outlined, "outlines")
                    .on_hover_text("Silhouettes around the molecule and where its depth steps, blurred by the lens as what they outline");
                if outlined != view.outline.is_some() {
                    view.outline = outlined.then_some(Outline::DEFAULT);
                }
                if let (Some(mut dof), Projection::Perspective(p)) = (dof, projection) {
                    let fov = p.fov.to_degrees();
                    let manual = lens::lens_controls(ui, &mut dof, &mut view, fov);
                    if dof.mode == DofMode::LensMask {
                        lens::lens_mask_readout(ui, readout);
                    }
                    let height = camera.physical_viewport_size().map_or(720.0, |s| s.y as f32);
                    let depths = lens::molecule_depths(&bounds, transform);
                    lens::coc_readout(ui, &dof, depths, fov, height);
                    if let Some(mut autofocus) = autofocus {
                        lens::autofocus_controls(ui, &mut autofocus, manual);
                    }
                }
            }
            ui.separator();
            movie::movie_section(
                ui,
                &mut draft,
                molecule.as_deref(),
                trajectory.as_deref(),
                occlusion.0,
                &mut commands,
            );
            ui.separator();
            ui.horizontal(|ui| {
                ui.label(format!("frame {:.1} ms ({:.0} fps)", state.frame_ms, 1000.0 / state.frame_ms.max(0.001)));
                let label = if help.0 { "hide shortcuts" } else { "shortcuts (H)" };
                if ui.button(label).clicked() {
                    commands.write(ViewerCommand::ToggleHelp);
                }
            });
        });
    // The 3D view is what the open panel leaves free (a collapsed one covers only its title).
    let left = shown.filter(|w| w.inner.is_some()).map_or(0.0, |w| w.response.rect.right() + PANEL_MARGIN);
    inset.set_if_neq(ViewInset { left, measured: true });
    Ok(())
}

/// Room between the panel and the 3D view's free part, logical pixels: the panel's own margin
/// from the window's edge.
const PANEL_MARGIN: f32 = 8.0;

/// The panel's title bar and frame, logical pixels.
const PANEL_TITLE_HEIGHT: f32 = 40.0;

/// The panel's width, logical pixels: fixed, so that the 3D view beside it does not move as
/// its content changes (wide rows wrap).
const PANEL_WIDTH: f32 = 270.0;

fn file_section(
    ui: &mut egui::Ui,
    state: &mut PanelState,
    molecule: Option<&Molecule>,
    problem: &LoadProblem,
    open: &mut MessageWriter<OpenFile>,
) {
    match molecule {
        Some(m) => {
            let s = &m.structure;
            ui.label(egui::RichText::new(&m.name).strong());
            let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
            ui.label(format!(
                "{} · {} · {}",
                plural(s.atoms.len(), "atom"),
                plural(s.residues.len(), "residue"),
                plural(s.chains.len(), "chain")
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
        ui.colored_label(ERROR_COLOR, error);
    }
    ui.horizontal(|ui| {
        let field =
            ui.add(egui::TextEdit::singleline(&mut state.path).hint_text("path/to/file.pdb").desired_width(160.0));
        let submitted = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("Open").clicked() || submitted) && !state.path.trim().is_empty() {
            open.write(OpenFile(state.path.trim().into()));
        }
    });
    ui.small("or drop a file on the window");
}

/// How molecules crossing the periodic box are shown, for a file that states a box. The choice
/// changes only when the user picks another (the molecule is then opened again in it).
fn pbc_controls(ui: &mut egui::Ui, pbc: &mut ResMut<PbcChoice>, molecule: &Molecule) {
    let s = &molecule.structure;
    let centre: PbcMode = match s.residues.iter().any(|r| crate::selection::words::is_protein(s, r)) {
        true => "center:protein",
        false => "center:not water and not ion",
    }
    .parse()
    .expect("a fixed selection parses");
    let mut mode = pbc.0.clone();
    ui.horizontal(|ui| {
        ui.label("periodic box");
        egui::ComboBox::from_id_salt("pbc").selected_text(mode.to_string()).show_ui(ui, |ui| {
            ui.selectable_value(&mut mode, PbcMode::AsRead, "off").on_hover_text("the file's coordinates");
            ui.selectable_value(&mut mode, PbcMode::Whole, "whole").on_hover_text("every molecule made whole");
            let label = centre.to_string();
            ui.selectable_value(&mut mode, centre, label)
                .on_hover_text("whole, the solute centred in the box, the rest wrapped around it");
        });
    });
    if mode != pbc.0 {
        pbc.0 = mode;
    }
}

/// Ambient occlusion on or off, its reach and strength. The settings change only when a value
/// does, so that an untouched panel starts no recomputation.
fn occlusion_controls(ui: &mut egui::Ui, occlusion: &mut ResMut<AmbientOcclusion>) {
    let mut settings = occlusion.0;
    ui.checkbox(&mut settings.enabled, "ambient occlusion");
    if settings.enabled {
        ui.add(egui::Slider::new(&mut settings.radius_angstrom, 1.0..=MAX_RADIUS_ANGSTROM).text("reach, Å"));
        ui.add(egui::Slider::new(&mut settings.strength, 0.0..=1.0).text("strength"));
    }
    if settings != occlusion.0 {
        occlusion.0 = settings;
    }
}

/// The style of the whole molecule, the selection's own style (a rule, as `--style
/// STYLE:SEL` adds one; a later rule wins) and the size the style draws at. The style is
/// written only when it changes: a write restyles every atom.
fn style_controls(
    ui: &mut egui::Ui,
    style: &mut ResMut<MoleculeStyle>,
    selected: &SelectedAtoms,
    molecule: Option<&Molecule>,
) {
    let mut base = style.base;
    egui::ComboBox::from_label("style").selected_text(base.name()).show_ui(ui, |ui| {
        for value in Style::ALL {
            ui.selectable_value(&mut base, value, value.name());
        }
    });
    if base != style.base {
        style.base = base;
    }
    ui.horizontal_wrapped(|ui| {
        match &selected.selection {
            Some(selection) => {
                ui.label("selection as").on_hover_text(format!("restyle {selection}"));
                for value in Style::ALL {
                    if ui.small_button(value.name()).clicked() {
                        // The selection's newest rule replaces any it had.
                        style.rules.retain(|(_, s)| s != selection);
                        style.rules.push((value, selection.clone()));
                    }
                }
            }
            None => {
                ui.add_enabled(false, egui::Label::new("select residues to restyle them"));
            }
        }
    });
    if !style.rules.is_empty()
        && ui.small_button(format!("clear {} restyled selection(s)", style.rules.len())).clicked()
    {
        style.rules.clear();
    }
    // ChimeraX's `surface`: one surface per chain, meeting at the interfaces.
    if let Some(molecule) = molecule
        && ui
            .small_button("a surface per chain")
            .on_hover_text("each chain's polymer wrapped in its own solvent-excluded surface")
            .clicked()
    {
        for chain in &molecule.structure.chains {
            if let Ok(selection) = format!("(protein or nucleic) and chain {}", chain.id).parse() {
                style.rules.retain(|(_, s)| *s != selection);
                style.rules.push((Style::Surface, selection));
            }
        }
    }
    // A polymer opens as cartoon (scene::OpeningLook); one click gives every atom as a sphere.
    if (style.base != Style::Spheres || !style.rules.is_empty())
        && ui.small_button("every atom as spheres").on_hover_text("the space-filling look, no cartoon").clicked()
    {
        style.base = Style::Spheres;
        style.rules.clear();
    }
    let mut sizes = style.sizes;
    match base {
        Style::Spheres => {
            ui.add(egui::Slider::new(&mut sizes.radius_scale, 0.2..=1.5).text("radius × vdW"));
        }
        Style::BallAndStick | Style::Licorice => {
            if base == Style::BallAndStick {
                ui.add(egui::Slider::new(&mut sizes.atom_scale, 0.1..=0.6).text("atoms × vdW"));
            }
            let mut bond = sizes.bond_radius(base).unwrap_or_default();
            ui.add(egui::Slider::new(&mut bond, 0.05..=0.6).text("bond radius Å"));
            if Some(bond) != sizes.bond_radius(base) {
                sizes.bond_radius = Some(bond);
            }
        }
        Style::Surface => {
            ui.add(egui::Slider::new(&mut sizes.probe, 0.0..=3.0).text("probe radius Å"));
        }
        Style::Cartoon | Style::Hidden => {}
    }
    if sizes != style.sizes {
        style.sizes = sizes;
    }
}
