//! Trackball camera control, as in PyMOL and ChimeraX: left drag rotates about the screen
//! axes, right or middle drag (or shift + left) pans, the wheel zooms, `R` returns to the
//! framed view. A newly loaded molecule is framed, and focused at its centre.

use crate::optics::LookAt;
use crate::render::DepthOfFieldSettings;
use crate::scene::Molecule;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

/// Radians of rotation per pixel of mouse motion.
const ROTATE_PER_PIXEL: f32 = 0.006;
/// Fraction of the distance zoomed per wheel line.
const ZOOM_PER_LINE: f32 = 0.12;

/// The camera orbits `target` at `distance` Å; `rotation` orients it (its -z looks at the
/// target).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub distance: f32,
    pub rotation: Quat,
    /// The framed view `R` returns to.
    pub home: (Vec3, f32, Quat),
}

impl OrbitCamera {
    pub fn from_look_at(look: &LookAt) -> Self {
        let rotation = Transform::from_translation(look.eye).looking_at(look.target, look.up).rotation;
        let distance = look.eye.distance(look.target);
        Self { target: look.target, distance, rotation, home: (look.target, distance, rotation) }
    }

    pub fn transform(&self) -> Transform {
        Transform::from_translation(self.target + self.rotation * Vec3::Z * self.distance).with_rotation(self.rotation)
    }

    /// Trackball rotation by a mouse motion in pixels (x right, y down).
    pub fn rotate(&mut self, delta: Vec2) {
        let yaw = Quat::from_rotation_y(-delta.x * ROTATE_PER_PIXEL);
        let pitch = Quat::from_rotation_x(-delta.y * ROTATE_PER_PIXEL);
        self.rotation = (self.rotation * yaw * pitch).normalize();
    }

    /// Moves the target in the screen plane so that it follows the mouse; `pixel_size` is
    /// the size of a pixel in Å at the target's depth.
    pub fn pan(&mut self, delta: Vec2, pixel_size: f32) {
        self.target += self.rotation * Vec3::new(-delta.x, delta.y, 0.0) * pixel_size;
    }

    pub fn zoom(&mut self, lines: f32) {
        self.distance = (self.distance * (1.0 - ZOOM_PER_LINE).powf(lines)).clamp(0.5, 1.0e6);
    }

    pub fn reset(&mut self) {
        (self.target, self.distance, self.rotation) = self.home;
    }
}

pub struct OrbitPlugin;

impl Plugin for OrbitPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(
            Update,
            (
                frame_new_molecule.run_if(resource_exists_and_changed::<Molecule>),
                control_orbit_camera,
                apply_orbit_camera,
            )
                .chain(),
        );
    }
}

/// Frames a new molecule and puts the focal plane through its centre.
fn frame_new_molecule(
    molecule: Res<Molecule>,
    mut cameras: Query<(&mut OrbitCamera, &Projection, &Camera, Option<&mut DepthOfFieldSettings>)>,
) {
    let Some((centre, radius)) = molecule.structure.bounding_sphere() else { return };
    for (mut orbit, projection, camera, dof) in &mut cameras {
        let (fov, aspect) = match projection {
            Projection::Perspective(p) => {
                (p.fov.to_degrees(), camera.logical_viewport_size().map_or(p.aspect_ratio, |s| s.x / s.y))
            }
            _ => (40.0, 1.0),
        };
        // Leave room for the atoms' radii around their centres.
        *orbit = OrbitCamera::from_look_at(&LookAt::framing(centre, radius + 2.0, fov, aspect));
        if let Some(mut dof) = dof {
            dof.lens.focus_distance = orbit.distance;
        }
    }
}

fn control_orbit_camera(
    buttons: Res<ButtonInput<MouseButton>>,
    keys: Res<ButtonInput<KeyCode>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    egui: Option<Res<EguiWantsInput>>,
    mut cameras: Query<(&mut OrbitCamera, &Projection, &Camera)>,
) {
    let pointer_taken = egui.as_ref().is_some_and(|e| e.wants_any_pointer_input());
    let keyboard_taken = egui.as_ref().is_some_and(|e| e.wants_any_keyboard_input());
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    // Motion that arrives with the press (a synthesized or very fast click) is not a drag.
    let dragging = |b: MouseButton| buttons.pressed(b) && !buttons.just_pressed(b);
    let panning =
        dragging(MouseButton::Right) || dragging(MouseButton::Middle) || (shift && dragging(MouseButton::Left));
    let rotating = dragging(MouseButton::Left) && !shift;
    let lines = match scroll.unit {
        MouseScrollUnit::Line => scroll.delta.y,
        MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
    };
    for (mut orbit, projection, camera) in &mut cameras {
        if !keyboard_taken && keys.just_pressed(KeyCode::KeyR) {
            orbit.reset();
        }
        if pointer_taken {
            continue;
        }
        if motion.delta != Vec2::ZERO && rotating {
            orbit.rotate(motion.delta);
        }
        if motion.delta != Vec2::ZERO && panning {
            let fov = match projection {
                Projection::Perspective(p) => p.fov,
                _ => 0.7,
            };
            let height = camera.logical_viewport_size().map_or(720.0, |s| s.y);
            let pixel_size = 2.0 * orbit.distance * (fov * 0.5).tan() / height;
            orbit.pan(motion.delta, pixel_size);
        }
        if lines != 0.0 {
            orbit.zoom(lines);
        }
    }
}

fn apply_orbit_camera(mut cameras: Query<(&OrbitCamera, &mut Transform), Changed<OrbitCamera>>) {
    for (orbit, mut transform) in &mut cameras {
        *transform = orbit.transform();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_round_trips_and_reset_returns_home() {
        let look = LookAt {
            eye: Vec3::new(1.0, 2.0, 30.0),
            target: Vec3::new(1.0, 2.0, 3.0),
            up: Vec3::Y,
            fov_y_degrees: 40.0,
        };
        let mut orbit = OrbitCamera::from_look_at(&look);
        assert!(orbit.transform().translation.distance(look.eye) < 1e-4);
        orbit.rotate(Vec2::new(120.0, -40.0));
        orbit.pan(Vec2::new(10.0, 0.0), 0.1);
        orbit.zoom(3.0);
        assert!(orbit.distance < 27.0);
        // Orbiting keeps the distance to the target.
        assert!((orbit.transform().translation.distance(orbit.target) - orbit.distance).abs() < 1e-3);
        orbit.reset();
        assert!(orbit.transform().translation.distance(look.eye) < 1e-4);
    }
}
