//! The image-based baseline, Bevy's own `DepthOfField` post-process (Gaussian or hexagonal
//! bokeh) blurring our sharp image, driven with a circle of confusion matched to ours. Its own
//! room, as each of our modes has one: it meets the rest only through [`DepthOfFieldSettings`].

use crate::optics::{DofMode, Lens};
use crate::render::dof::DepthOfFieldSettings;
use crate::scene::Molecule;
use bevy::post_process::dof::{DepthOfField, DepthOfFieldMode};
use bevy::prelude::*;

/// Bevy's blur on the cameras in a Bevy mode.
pub struct BevyBlurPlugin;

impl Plugin for BevyBlurPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(PostUpdate, apply_bevy_depth_of_field);
    }
}

/// Bevy's lens for the same circle of confusion as ours.
///
/// Bevy's CoC diameter in pixels is `f^2 |z - z_f| H / (s N z (z_f - f))` (sensor height
/// `s`, focal length `f = s / (2 tan(fov / 2))`, f-number `N`); ours is twice
/// `c_px = a |z - z_f| H / (2 z_f z tan(fov / 2))`. They agree for every depth when
/// `N = s z_f / (4 a tan(fov / 2) (z_f - f))`, whatever `s`; a small `s` keeps `f << z_f`.
///
/// `max_depth` is the depth Bevy gives the background (it reads an infinite depth as no blur
/// at all); Bevy's own advice is the far end of the scene, the fairest setting for the
/// baseline: the background then blurs like the back of the molecule.
pub fn matched_bevy_depth_of_field(
    lens: &Lens,
    fov_y_radians: f32,
    mode: DepthOfFieldMode,
    max_depth: f32,
) -> DepthOfField {
    let sensor_height = 1.0e-3;
    let tan = (0.5 * fov_y_radians).tan();
    let focal_length = 0.5 * sensor_height / tan;
    let f_number = if lens.aperture_radius > 0.0 {
        sensor_height * lens.focus_distance / (4.0 * lens.aperture_radius * tan * (lens.focus_distance - focal_length))
    } else {
        f32::MAX
    };
    DepthOfField {
        mode,
        focal_distance: lens.focus_distance,
        sensor_height,
        aperture_f_stops: f_number,
        // Our strongest standard view blurs up to about 150 px across.
        max_circle_of_confusion_diameter: 512.0,
        max_depth,
    }
}

/// Keeps Bevy's `DepthOfField` on the cameras in a Bevy mode, matched to their lens, with the
/// background at the far end of the molecule; a camera in another mode, or that lost its
/// settings, loses it.
pub fn apply_bevy_depth_of_field(
    mut commands: Commands,
    cameras: Query<(Entity, Ref<DepthOfFieldSettings>, Ref<Projection>, Ref<GlobalTransform>, Has<DepthOfField>)>,
    mut removed: RemovedComponents<DepthOfFieldSettings>,
    molecule: Option<Res<Molecule>>,
) {
    for entity in removed.read() {
        if let Ok(mut camera) = commands.get_entity(entity) {
            camera.remove::<DepthOfField>();
        }
    }
    let molecule_changed = molecule.as_ref().is_some_and(|m| m.is_changed());
    let bounds = molecule.and_then(|m| m.structure.bounding_sphere());
    for (entity, settings, projection, transform, has_bevy_dof) in &cameras {
        if !(molecule_changed || settings.is_changed() || projection.is_changed() || transform.is_changed()) {
            continue;
        }
        let fov = match &*projection {
            Projection::Perspective(p) => p.fov,
            _ => continue,
        };
        let bevy_mode = match settings.mode {
            DofMode::BevyGaussian => Some(DepthOfFieldMode::Gaussian),
            DofMode::BevyBokeh => Some(DepthOfFieldMode::Bokeh),
            _ => None,
        };
        match bevy_mode {
            Some(mode) => {
                let far = bounds.map_or(f32::INFINITY, |(centre, radius)| {
                    transform.forward().dot(centre - transform.translation()) + radius + 2.0
                });
                commands.entity(entity).insert(matched_bevy_depth_of_field(&settings.lens, fov, mode, far));
            }
            None if has_bevy_dof => {
                commands.entity(entity).remove::<DepthOfField>();
            }
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bevy's formula (bevy_post_process dof.wgsl, `calculate_circle_of_confusion`).
    fn bevy_coc_diameter_px(dof: &DepthOfField, fov: f32, depth: f32, height: f32) -> f32 {
        let f = 0.5 * dof.sensor_height / (0.5 * fov).tan();
        let scale = f * f / (dof.sensor_height * dof.aperture_f_stops);
        scale * (depth - dof.focal_distance).abs() / (depth * (dof.focal_distance - f)) * height
    }

    #[test]
    fn bevy_sees_our_circle_of_confusion() {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        let fov = 40f32.to_radians();
        let dof = matched_bevy_depth_of_field(&lens, fov, DepthOfFieldMode::Bokeh, 200.0);
        for depth in [95.0, 110.0, 130.0, 150.0] {
            let ours = 2.0 * lens.coc_radius_pixels(depth, 40.0, 720.0);
            let bevy = bevy_coc_diameter_px(&dof, fov, depth, 720.0);
            assert!((ours - bevy).abs() < 1e-3 * ours, "{depth}: {ours} vs {bevy}");
        }
    }
}
