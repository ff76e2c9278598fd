//! Trackball camera control, as in PyMOL and ChimeraX: left drag rotates about the screen
//! axes, right or middle drag (or shift + left) pans, the wheel zooms and ctrl + wheel moves
//! the focal plane. A newly loaded molecule is framed, and focused at its centre. Resetting
//! the view and framing the selection (ChimeraX `view sel`: the orientation stays) are eased
//! flights, not jumps.

use super::commands::ViewerCommand;
use super::view_area::{ViewInset, free_aspect};
use crate::focus::{Autofocus, SelectedAtoms};
use crate::optics::LookAt;
use crate::render::DepthOfFieldSettings;
use crate::scene::{AtomPosition, AtomPositions, AtomRadius, Molecule, MoleculeEntities};
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

/// Radians of rotation per pixel of mouse motion.
const ROTATE_PER_PIXEL: f32 = 0.006;
/// Fraction of the distance zoomed per wheel line.
const ZOOM_PER_LINE: f32 = 0.12;
/// Fraction of the focus distance moved per wheel line with ctrl held.
const FOCUS_PER_LINE: f32 = 0.03;
/// Å added around a framed selection, and the smallest radius framed.
const FRAMING_MARGIN: f32 = 4.0;
const MIN_FRAMED_RADIUS: f32 = 10.0;
/// How long resetting the view or framing the selection takes, s.
const FLIGHT_SECONDS: f32 = 0.6;

/// Where an orbit camera is: the point it orbits, its distance from it and its orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitPose {
    /// The point the camera orbits and looks at.
    pub target: Vec3,
    /// Distance from the target to the eye, Å.
    pub distance: f32,
    /// The camera's orientation.
    pub rotation: Quat,
}

impl OrbitPose {
    /// The pose `s` of the way from `self` to `to` (0..=1), eased in and out (smoothstep), the
    /// distance interpolated geometrically so that zooming in and out feel alike.
    pub fn eased_towards(&self, to: &OrbitPose, s: f32) -> OrbitPose {
        let s = s.clamp(0.0, 1.0);
        let e = s * s * (3.0 - 2.0 * s);
        OrbitPose {
            target: self.target.lerp(to.target, e),
            distance: self.distance * (to.distance / self.distance).powf(e),
            rotation: self.rotation.slerp(to.rotation, e),
        }
    }
}

/// A camera on its way to a pose; any drag or wheel takes the camera back from it.
#[derive(Component, Clone, Copy, Debug)]
pub struct OrbitFlight {
    /// Where the flight starts.
    pub from: OrbitPose,
    /// Where it ends.
    pub to: OrbitPose,
    /// Seconds flown so far.
    pub elapsed: f32,
    /// Seconds the flight takes.
    pub duration: f32,
}

/// The camera orbits `target` at `distance` Å; `rotation` orients it (its -z looks at the
/// target).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point the camera orbits and looks at.
    pub target: Vec3,
    /// Distance from the target to the eye, Å.
    pub distance: f32,
    /// The camera's orientation.
    pub rotation: Quat,
    /// The framed view `R` returns to.
    pub home: OrbitPose,
}

impl OrbitCamera {
    /// The orbit that sees what `look` sees.
    pub fn from_look_at(look: &LookAt) -> Self {
        let rotation = Transform::from_translation(look.eye).looking_at(look.target, look.up).rotation;
        let distance = look.eye.distance(look.target);
        Self { target: look.target, distance, rotation, home: OrbitPose { target: look.target, distance, rotation } }
    }

    /// Target, distance and orientation.
    pub fn pose(&self) -> OrbitPose {
        OrbitPose { target: self.target, distance: self.distance, rotation: self.rotation }
    }

    /// Takes this pose.
    pub fn set_pose(&mut self, pose: &OrbitPose) {
        (self.target, self.distance, self.rotation) = (pose.target, pose.distance, pose.rotation);
    }

    /// The camera transform of this orbit.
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

    /// Moves in (positive `lines`) or out by mouse-wheel lines, a fixed fraction of the distance each.
    pub fn zoom(&mut self, lines: f32) {
        self.distance = (self.distance * (1.0 - ZOOM_PER_LINE).powf(lines)).clamp(0.5, 1.0e6);
    }

    /// Back to the pose it started with (its home).
    pub fn reset(&mut self) {
        let home = self.home;
        self.set_pose(&home);
    }

    /// The pose that frames a sphere (centre, radius in Å) with this camera's orientation.
    pub fn framing(&self, centre: Vec3, radius: f32, fov_y_degrees: f32, aspect: f32) -> OrbitPose {
        let look = LookAt::framing(centre, radius, fov_y_degrees, aspect);
        OrbitPose { target: centre, distance: look.eye.distance(look.target), rotation: self.rotation }
    }
}

/// The smallest sphere around these atom spheres' bounding box that holds them all:
/// centre and radius, Å.
pub fn sphere_around(atoms: impl Iterator<Item = (Vec3, f32)> + Clone) -> Option<(Vec3, f32)> {
    let (lo, hi) = atoms.clone().fold(None, |acc: Option<(Vec3, Vec3)>, (p, r)| {
        let (lo, hi) = acc.unwrap_or((p, p));
        Some((lo.min(p - r), hi.max(p + r)))
    })?;
    let centre = (lo + hi) * 0.5;
    Some((centre, atoms.map(|(p, r)| p.distance(centre) + r).fold(0.0, f32::max)))
}

/// Orbit, pan and zoom with the mouse, and camera flights.
pub struct OrbitPlugin;

impl Plugin for OrbitPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<FrameAtoms>().add_systems(
            Update,
            (frame_new_molecule, start_flights, control_orbit_camera, fly_orbit_cameras, apply_orbit_camera).chain(),
        );
    }
}

/// Vertical field of view in degrees and the aspect ratio of the part of the window the
/// camera shows its subject in (beside the panel).
fn fov_and_aspect(projection: &Projection, camera: &Camera, inset: ViewInset) -> (f32, f32) {
    match projection {
        Projection::Perspective(p) => (p.fov.to_degrees(), free_aspect(camera, inset).unwrap_or(p.aspect_ratio)),
        _ => (40.0, 1.0),
    }
}

/// Asks for the atoms where they are now to be framed afresh (and that view to become the one
/// `R` returns to): a trajectory whose frames are not in the structure file's frame.
#[derive(Message, Clone, Copy, Debug)]
pub struct FrameAtoms;

/// Frames a new molecule (its structure's coordinates) or, on [`FrameAtoms`], the atoms where
/// they are, in its opening view (`LookAt::opening`: along the smallest principal axis of the
/// atoms neither water nor ions, the longest across the window, PyMOL's `orient`), and puts
/// the focal plane through the centre.
fn frame_new_molecule(
    mut commands: Commands,
    molecule: Option<Res<Molecule>>,
    mut requests: MessageReader<FrameAtoms>,
    positions: AtomPositions,
    mut cameras: Query<(Entity, &mut OrbitCamera, &Projection, &Camera, Option<&mut DepthOfFieldSettings>)>,
    inset: Res<ViewInset>,
    mut measured_before: Local<bool>,
) {
    let requested = requests.read().count() > 0;
    // The first view waits for the panel to say how much of the window it covers.
    let first_measured = inset.measured && !*measured_before;
    *measured_before = inset.measured;
    let Some(molecule) = molecule else { return };
    if !inset.measured || !(requested || molecule.is_changed() || first_measured) {
        return;
    }
    use crate::selection::words::{solute_atoms, solute_positions};
    let points: Vec<Vec3> = if requested {
        solute_atoms(&molecule.structure).into_iter().filter_map(|i| positions.get(i)).collect()
    } else {
        solute_positions(&molecule.structure)
    };
    for (entity, mut orbit, projection, camera, dof) in &mut cameras {
        let (fov, aspect) = fov_and_aspect(projection, camera, *inset);
        let Some(look) = LookAt::opening(&points, fov, aspect) else { continue };
        commands.entity(entity).remove::<OrbitFlight>();
        *orbit = OrbitCamera::from_look_at(&look);
        if let Some(mut dof) = dof {
            dof.lens.focus_distance = orbit.distance;
        }
    }
}

/// Reset and frame-selection commands start flights.
fn start_flights(
    mut commands: Commands,
    mut requests: MessageReader<ViewerCommand>,
    molecule: Option<Res<Molecule>>,
    selected: Option<Res<SelectedAtoms>>,
    entities: Res<MoleculeEntities>,
    atoms: Query<(&AtomPosition, &AtomRadius)>,
    mut cameras: Query<(Entity, &OrbitCamera, &Projection, &Camera, Option<&mut Autofocus>)>,
    inset: Res<ViewInset>,
) {
    for request in requests.read() {
        for (entity, orbit, projection, camera, autofocus) in &mut cameras {
            let to = match request {
                ViewerCommand::ResetView => orbit.home,
                ViewerCommand::FrameSelection => {
                    let Some(molecule) = &molecule else { continue };
                    let structure = &molecule.structure;
                    let chosen = selected.as_ref().map_or(&[][..], |s| &s.atoms[..]);
                    // Nothing selected frames everything, as ChimeraX `view` does.
                    let everything: Vec<u32>;
                    let indices = if chosen.is_empty() {
                        everything = (0..structure.atoms.len() as u32).collect();
                        &everything[..]
                    } else {
                        chosen
                    };
                    let spheres = indices
                        .iter()
                        .filter_map(|&i| entities.atoms.get(i as usize))
                        .filter_map(|&e| atoms.get(e).ok())
                        .map(|(p, r)| (p.0, r.0));
                    let Some((centre, radius)) = sphere_around(spheres) else { continue };
                    // Some room around the selection: a lone residue is seen among its neighbours.
                    let radius = (radius + FRAMING_MARGIN).max(MIN_FRAMED_RADIUS);
                    let (fov, aspect) = fov_and_aspect(projection, camera, *inset);
                    if let Some(mut autofocus) = autofocus.filter(|a| !a.enabled && !chosen.is_empty()) {
                        autofocus.enabled = true;
                    }
                    orbit.framing(centre, radius, fov, aspect)
                }
                _ => continue,
            };
            commands.entity(entity).insert(OrbitFlight {
                from: orbit.pose(),
                to,
                elapsed: 0.0,
                duration: FLIGHT_SECONDS,
            });
        }
    }
}

fn fly_orbit_cameras(
    mut commands: Commands,
    time: Res<Time>,
    mut cameras: Query<(Entity, &mut OrbitCamera, &mut OrbitFlight)>,
) {
    for (entity, mut orbit, mut flight) in &mut cameras {
        flight.elapsed += time.delta_secs();
        let s = flight.elapsed / flight.duration.max(1e-3);
        orbit.set_pose(&flight.from.eased_towards(&flight.to, s));
        if s >= 1.0 {
            commands.entity(entity).remove::<OrbitFlight>();
        }
    }
}

fn control_orbit_camera(
    mut commands: Commands,
    buttons: Res<ButtonInput<MouseButton>>,
    keys: Res<ButtonInput<KeyCode>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    egui: Option<Res<EguiWantsInput>>,
    mut cameras: Query<(
        Entity,
        &mut OrbitCamera,
        &Projection,
        &Camera,
        Option<&mut DepthOfFieldSettings>,
        Option<&mut Autofocus>,
    )>,
) {
    let pointer_taken = egui.as_ref().is_some_and(|e| e.wants_any_pointer_input());
    let shift = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    // Motion that arrives with the press (a synthesized or very fast click) is not a drag.
    let dragging = |b: MouseButton| buttons.pressed(b) && !buttons.just_pressed(b);
    let panning =
        dragging(MouseButton::Right) || dragging(MouseButton::Middle) || (shift && dragging(MouseButton::Left));
    let rotating = dragging(MouseButton::Left) && !shift;
    let lines = match scroll.unit {
        MouseScrollUnit::Line => scroll.delta.y,
        MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
    };
    for (entity, mut orbit, projection, camera, dof, autofocus) in &mut cameras {
        if pointer_taken {
            continue;
        }
        let moving = (motion.delta != Vec2::ZERO && (rotating || panning)) || lines != 0.0;
        if moving {
            commands.entity(entity).remove::<OrbitFlight>();
        }
        if ctrl && lines != 0.0 {
            // Manual focus: the wheel pushes the focal plane away or pulls it in.
            if let Some(mut dof) = dof {
                dof.lens.focus_distance = (dof.lens.focus_distance * (1.0 + FOCUS_PER_LINE).powf(-lines)).max(0.01);
            }
            if let Some(mut autofocus) = autofocus {
                autofocus.enabled = false;
            }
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

    #[test]
    fn flights_ease_from_pose_to_pose() {
        let from = OrbitPose { target: Vec3::ZERO, distance: 100.0, rotation: Quat::IDENTITY };
        let to = OrbitPose { target: Vec3::new(10.0, 0.0, 0.0), distance: 25.0, rotation: Quat::from_rotation_y(1.0) };
        assert_eq!(from.eased_towards(&to, 0.0), from);
        let end = from.eased_towards(&to, 1.0);
        assert!(end.target.distance(to.target) < 1e-5 && (end.distance - 25.0).abs() < 1e-3);
        assert!(end.rotation.angle_between(to.rotation) < 1e-4);
        // Monotonic, slow at both ends, halfway in distance (geometrically) at the middle.
        let xs: Vec<f32> = (0..=20).map(|i| from.eased_towards(&to, i as f32 / 20.0).target.x).collect();
        assert!(xs.windows(2).all(|w| w[1] >= w[0]));
        assert!(xs[1] - xs[0] < xs[11] - xs[10]);
        assert!((from.eased_towards(&to, 0.5).distance - 50.0).abs() < 1e-3);
    }

    #[test]
    fn framing_holds_every_sphere() {
        let atoms = [(Vec3::new(-5.0, 0.0, 0.0), 1.0), (Vec3::new(5.0, 2.0, 0.0), 2.0)];
        let (centre, radius) = sphere_around(atoms.into_iter()).unwrap();
        for (p, r) in atoms {
            assert!(p.distance(centre) + r <= radius + 1e-5);
        }
        assert!(sphere_around(std::iter::empty()).is_none());
        let orbit = OrbitCamera::from_look_at(&LookAt {
            eye: Vec3::Z * 50.0,
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_degrees: 40.0,
        });
        let pose = orbit.framing(centre, radius, 40.0, 16.0 / 9.0);
        assert_eq!((pose.target, pose.rotation), (centre, orbit.rotation));
        // The sphere's angular radius fits the vertical half field of view.
        assert!(radius / pose.distance <= 20f32.to_radians().sin() + 1e-4);
    }
}
