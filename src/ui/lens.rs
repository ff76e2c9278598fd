//! Lens controls: depth-of-field mode, focus distance and f-number, what the lens does to the
//! molecule (CoC at its near and far ends, the sharp depth range), the focal-plane overlay,
//! and autofocus. Values are written back only when they really changed, so that the
//! reference keeps accumulating while nothing moves.

use crate::focus::{Autofocus, FocusPoint};
use crate::render::{DepthOfFieldSettings, DofMode, LensMaskReadout, MoleculeView};
use crate::scene::AtomBounds;
use bevy::prelude::*;
use bevy_egui::egui;

/// Returns whether the user moved the focus by hand.
pub fn lens_controls(
    ui: &mut egui::Ui,
    dof: &mut Mut<DepthOfFieldSettings>,
    view: &mut Mut<MoleculeView>,
    fov_y_degrees: f32,
) -> bool {
    let mut edited = **dof;
    egui::ComboBox::from_label("depth of field (D)").selected_text(edited.mode.name()).show_ui(ui, |ui| {
        for (name, mode) in DofMode::ALL {
            ui.selectable_value(&mut edited.mode, mode, name);
        }
    });
    let far = (edited.lens.focus_distance * 2.0).max(50.0);
    let manual = ui
        .add(egui::Slider::new(&mut edited.lens.focus_distance, 1.0..=far).suffix(" Å").text("focus distance"))
        .changed();
    let mut f_number = edited.lens.f_number(fov_y_degrees).clamp(0.25, 64.0);
    let f_changed =
        ui.add(egui::Slider::new(&mut f_number, 0.25..=64.0).logarithmic(true).prefix("f/").text("f-number")).changed();
    if f_changed {
        edited.lens.aperture_radius = crate::optics::Lens::from_f_number(1.0, f_number, fov_y_degrees).aperture_radius;
    }
    ui.small(format!("aperture radius {:.2} Å (35 mm equivalent, 1 Å = 1 mm)", edited.lens.aperture_radius));
    if edited.mode != dof.mode && matches!(edited.mode, DofMode::Reference | DofMode::LensMask) {
        edited.samples = edited.mode.default_samples();
    }
    if matches!(edited.mode, DofMode::Reference | DofMode::LensMask) {
        let most = edited.mode.max_samples().min(1024);
        edited.samples = edited.samples.min(most);
        ui.add(egui::Slider::new(&mut edited.samples, 16..=most).logarithmic(true).text("lens samples"));
        ui.small(if edited.mode == DofMode::Reference {
            "refines while the view stands still"
        } else {
            "all samples every frame: exact, and costly on a CPU"
        });
    }
    if edited != **dof {
        **dof = edited;
    }
    let mut overlay = view.show_focal_plane;
    ui.checkbox(&mut overlay, "show the focal plane (O)");
    if overlay != view.show_focal_plane {
        view.show_focal_plane = overlay;
    }
    manual
}

/// What the lens-mask mode's last read-back frame counted; lost fragments in the error colour
/// (the pool grows by itself, so they last a frame or two).
pub fn lens_mask_readout(ui: &mut egui::Ui, readout: Option<&LensMaskReadout>) {
    let Some(LensMaskReadout(stats)) = readout else { return };
    ui.small(format!("{} fragments listed, at most {} in a pixel", stats.fragments, stats.longest_list));
    if stats.lost_fragments > 0 {
        let text = format!("{} fragments lost to a full pool (growing it)", stats.lost_fragments);
        ui.colored_label(super::theme::ERROR_COLOR, egui::RichText::new(text).small());
    }
}

/// View depths of the molecule's nearest and farthest points from this camera, Å.
pub fn molecule_depths(bounds: &AtomBounds, camera: &GlobalTransform) -> Option<(f32, f32)> {
    let (centre, radius) = bounds.0?;
    let depth = camera.forward().dot(centre - camera.translation());
    Some((depth - radius, depth + radius))
}

/// CoC radii in pixels at the molecule's near and far ends, and where it is sharp.
pub fn coc_readout(
    ui: &mut egui::Ui,
    dof: &DepthOfFieldSettings,
    depths: Option<(f32, f32)>,
    fov_y_degrees: f32,
    height: f32,
) {
    if dof.mode == DofMode::Off {
        ui.small("pinhole camera: everything is sharp");
        return;
    }
    let lens = dof.lens;
    if let Some((near, far)) = depths {
        let coc = |z: f32| lens.coc_radius_pixels(z.max(0.1), fov_y_degrees, height);
        ui.small(format!("CoC radius: {:.1} px at the near end, {:.1} px at the far end", coc(near), coc(far)));
    }
    let (sharp_near, sharp_far) = lens.depth_of_field(fov_y_degrees, height, 1.0);
    let far_text = if sharp_far.is_finite() { format!("{sharp_far:.1} Å") } else { "infinity".into() };
    ui.small(format!("sharp (CoC ≤ 1 px) from {sharp_near:.1} Å to {far_text}"));
}

/// Autofocus on the selection (with none, on the molecule's centre); moving the focus by hand
/// switches it off.
pub fn autofocus_controls(ui: &mut egui::Ui, autofocus: &mut Mut<Autofocus>, manual_focus: bool) {
    let mut edited = **autofocus;
    if manual_focus {
        edited.enabled = false;
    }
    ui.checkbox(&mut edited.enabled, "autofocus (A)")
        .on_hover_text("on the selection; with none, on the molecule's centre");
    ui.horizontal(|ui| {
        ui.selectable_value(&mut edited.point, FocusPoint::Centroid, "centroid");
        ui.selectable_value(&mut edited.point, FocusPoint::NearestSurface, "nearest surface");
    });
    ui.add(egui::Slider::new(&mut edited.pull_duration, 0.0..=3.0).suffix(" s").text("focus pull"));
    match (edited.enabled, autofocus.target) {
        (true, Some(target)) => ui.small(format!("focusing at {target:.1} Å")),
        (true, None) => ui.small("nothing to focus on yet"),
        (false, _) => ui.small("manual focus"),
    };
    let changed = (edited.enabled, edited.point, edited.pull_duration)
        != (autofocus.enabled, autofocus.point, autofocus.pull_duration);
    if changed {
        **autofocus = edited;
    }
}
