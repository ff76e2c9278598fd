//! Labels and distances in the window: drawn with egui over the 3D view (beneath the panel),
//! in the face and the layout a render draws them with, and their section of the panel (label
//! the selection, the distances measured with ctrl + shift + click, each removable).

use crate::annotate::format::LabelFormat;
use crate::annotate::overlay::{
    DASH_WIDTHS, Palette, ScreenLabel, ScreenLine, arrange, halo_width, line_width, text_pixels,
};
use crate::annotate::{Distance, residue_labels};
use crate::focus::SelectedAtoms;
use crate::render::DepthOfFieldSettings;
use crate::scene::annotations::{OverlayView, screen_annotations};
use crate::scene::ray_cast::PickTargets;
use crate::scene::{AtomPositions, AtomRevision, Molecule, PendingDistance, SceneAnnotations};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

/// What was drawn last and for which camera, atoms and annotations: a still view costs no ray
/// casts.
#[derive(Default)]
pub struct DrawnAnnotations {
    key: Option<([f32; 16], Vec2, AtomRevision)>,
    labels: Vec<ScreenLabel>,
    lines: Vec<ScreenLine>,
}

fn color(rgb: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

/// Paints the labels and distance lines over the 3D view.
pub fn draw_scene_annotations(
    mut contexts: EguiContexts,
    annotations: Res<SceneAnnotations>,
    pending: Res<PendingDistance>,
    cameras: Query<(&Camera, &GlobalTransform), With<DepthOfFieldSettings>>,
    positions: AtomPositions,
    molecule: Option<Res<Molecule>>,
    revision: Res<AtomRevision>,
    targets: PickTargets,
    mut drawn: Local<DrawnAnnotations>,
) -> Result {
    let Some((camera, transform)) = cameras.iter().next() else { return Ok(()) };
    let Some(size) = camera.logical_viewport_size() else { return Ok(()) };
    if annotations.0.is_empty() && pending.0.is_none() {
        return Ok(());
    }
    let view = OverlayView::of(camera, transform, size);
    let position = |i: u32| positions.get(i);
    let key = Some((view.clip_from_world.to_cols_array(), size, *revision));
    if drawn.key != key || annotations.is_changed() {
        let residue = |i: u32| Some(molecule.as_ref()?.structure.atoms.get(i as usize)?.residue);
        (drawn.labels, drawn.lines) = screen_annotations(&annotations.0, &view, position, residue, &targets);
        drawn.key = key;
    }
    let background = match camera.clear_color {
        ClearColorConfig::Custom(c) => c.to_srgba().to_u8_array_no_alpha(),
        _ => [0; 3],
    };
    let palette = Palette::for_background(background);
    let ctx = contexts.ctx_mut()?;
    let painter = ctx.layer_painter(egui::LayerId::background());
    let px = text_pixels(size.y);
    let font = egui::FontId::proportional(px);
    let halo = halo_width(px);
    let pos = |p: Vec2| egui::pos2(p.x, p.y);
    for line in &drawn.lines {
        let points = [pos(line.ends[0]), pos(line.ends[1])];
        let width = line_width(px);
        painter.extend(egui::Shape::dashed_line(
            &points,
            egui::Stroke::new(width + 2.0 * halo, color(palette.halo)),
            DASH_WIDTHS[0] * width,
            DASH_WIDTHS[1] * width,
        ));
        painter.extend(egui::Shape::dashed_line(
            &points,
            egui::Stroke::new(width, color(palette.line)),
            DASH_WIDTHS[0] * width,
            DASH_WIDTHS[1] * width,
        ));
    }
    let measure = |t: &str| {
        let size = painter.layout_no_wrap(t.to_string(), font.clone(), egui::Color32::WHITE).size();
        Vec2::new(size.x, size.y) + Vec2::splat(2.0 * halo)
    };
    for (text, rect) in arrange(&drawn.labels, &drawn.lines, size, px * 0.2, measure) {
        let centre = pos(rect.centre());
        // A halo of the text drawn around it, then the text.
        for k in 0..8 {
            let angle = k as f32 * std::f32::consts::FRAC_PI_4;
            let offset = egui::vec2(angle.cos(), angle.sin()) * halo;
            painter.text(centre + offset, egui::Align2::CENTER_CENTER, &text, font.clone(), color(palette.halo));
        }
        painter.text(centre, egui::Align2::CENTER_CENTER, &text, font.clone(), color(palette.text));
    }
    // The first end of a distance being measured.
    if let Some(p) = pending.0.and_then(position).and_then(|p| view.project(p)) {
        painter.circle_stroke(pos(p.0), px * 0.4, egui::Stroke::new(line_width(px), color(palette.line)));
    }
    Ok(())
}

/// What the panel's labels and distances section reads and edits.
#[derive(bevy::ecs::system::SystemParam)]
pub struct AnnotationControls<'w, 's> {
    annotations: ResMut<'w, SceneAnnotations>,
    positions: AtomPositions<'w, 's>,
}

/// The panel's labels and distances: label the selection, clear the labels, the distances
/// measured (each with its length now, removable).
pub fn annotations_section(
    ui: &mut egui::Ui,
    controls: &mut AnnotationControls,
    molecule: &Molecule,
    selected: &SelectedAtoms,
) {
    let structure = &molecule.structure;
    let AnnotationControls { annotations, positions } = controls;
    let positions = |i: u32| positions.get(i);
    ui.horizontal_wrapped(|ui| {
        let label = ui.add_enabled(!selected.residues.is_empty(), egui::Button::new("label selection"));
        if label.on_hover_text("label each selected residue at its CA").clicked() {
            let labels = residue_labels(structure, &selected.residues, &LabelFormat::default());
            let new: Vec<_> = labels.into_iter().filter(|l| !annotations.0.labels.contains(l)).collect();
            annotations.0.labels.extend(new);
        }
        if ui.add_enabled(!annotations.0.labels.is_empty(), egui::Button::new("clear labels")).clicked() {
            annotations.0.labels.clear();
        }
        let mut occluded = annotations.0.show_occluded;
        ui.checkbox(&mut occluded, "hidden too").on_hover_text("show the labels the molecule hides");
        if occluded != annotations.0.show_occluded {
            annotations.0.show_occluded = occluded;
        }
    });
    let mut removed = None;
    for (k, distance) in annotations.0.distances.iter().enumerate() {
        let name = |set: &[u32]| match set {
            [atom] => {
                let a = &structure.atoms[*atom as usize];
                let r = structure.residue_of(a);
                format!("{}{} {}", r.name, r.number, a.name)
            }
            atoms => format!("{} atoms", atoms.len()),
        };
        let length = atom_distance(distance, &positions);
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("{} – {}: {}", name(&distance.a), name(&distance.b), length));
            if ui.small_button("🗙").on_hover_text("remove this distance").clicked() {
                removed = Some(k);
            }
        });
    }
    if let Some(k) = removed {
        annotations.0.distances.remove(k);
    }
    ui.small("ctrl + shift + click two atoms: their distance");
}

/// A distance's length now, as the panel lists it (two decimals).
fn atom_distance(distance: &Distance, positions: &impl Fn(u32) -> Option<Vec3>) -> String {
    let length = distance.length(|i| positions(i).unwrap_or(Vec3::NAN));
    if length.is_finite() { format!("{length:.2} Å") } else { "-".into() }
}
