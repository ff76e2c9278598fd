//! Exact ray-sphere picking against the atoms as drawn (centre and radius), the nearest hit
//! winning; and click-to-focus: a click on an atom puts the focal plane at its surface.

use crate::focus::Autofocus;
use crate::render::DepthOfFieldSettings;
use crate::scene::{AtomPosition, AtomRadius};
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::input::EguiWantsInput;

/// The nearest sphere the ray (origin, unit direction) enters in front of its origin:
/// (index in the iteration, distance along the ray).
pub fn nearest_hit(origin: Vec3, dir: Vec3, spheres: impl Iterator<Item = (Vec3, f32)>) -> Option<(usize, f32)> {
    spheres
        .enumerate()
        .filter_map(|(i, (centre, radius))| {
            let oc = centre - origin;
            let t = oc.dot(dir);
            let closest2 = oc.length_squared() - t * t;
            let half = (radius * radius - closest2).sqrt();
            (closest2 <= radius * radius && t + half > 0.0)
                .then(|| (i, if t - half > 0.0 { t - half } else { t + half }))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Pixels the mouse may move between press and release for the release to count as a click.
const CLICK_SLOP: f32 = 4.0;

/// Where the left button went down, to tell clicks from drags.
#[derive(Default)]
pub struct PressedAt(Option<Vec2>);

pub fn focus_on_clicked_atom(
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    egui: Option<Res<EguiWantsInput>>,
    atoms: Query<(&AtomPosition, &AtomRadius)>,
    mut cameras: Query<(&Camera, &GlobalTransform, &mut DepthOfFieldSettings, Option<&mut Autofocus>)>,
    mut pressed: Local<PressedAt>,
) {
    let Some(cursor) = windows.single().ok().and_then(|w| w.cursor_position()) else { return };
    if egui.is_some_and(|e| e.wants_any_pointer_input()) {
        pressed.0 = None;
        return;
    }
    if buttons.just_pressed(MouseButton::Left) {
        pressed.0 = Some(cursor);
    }
    if !buttons.just_released(MouseButton::Left) {
        return;
    }
    let Some(start) = pressed.0.take().filter(|s| s.distance(cursor) <= CLICK_SLOP) else { return };
    for (camera, transform, mut dof, autofocus) in &mut cameras {
        let Ok(ray) = camera.viewport_to_world(transform, start) else { continue };
        let hit = nearest_hit(ray.origin, *ray.direction, atoms.iter().map(|(p, r)| (p.0, r.0)));
        if let Some((_, t)) = hit {
            let point = ray.origin + *ray.direction * t;
            dof.lens.focus_distance = transform.forward().dot(point - transform.translation()).max(0.01);
            // Manual focus wins until autofocus is switched back on.
            if let Some(mut autofocus) = autofocus {
                autofocus.enabled = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_atom_wins() {
        let spheres =
            [(Vec3::new(0.0, 0.0, -20.0), 1.5), (Vec3::new(0.2, 0.0, -10.0), 1.5), (Vec3::new(5.0, 0.0, -5.0), 1.0)];
        let (i, t) = nearest_hit(Vec3::ZERO, Vec3::NEG_Z, spheres.into_iter()).unwrap();
        assert_eq!(i, 1);
        assert!((t - (10.0 - (1.5f32 * 1.5 - 0.04).sqrt())).abs() < 1e-4);
        assert!(nearest_hit(Vec3::ZERO, Vec3::Z, spheres.into_iter()).is_none(), "behind the eye");
        assert!(nearest_hit(Vec3::ZERO, Vec3::X, spheres.into_iter()).is_none());
    }
}
