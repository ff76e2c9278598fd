//! A movie shown through the app's own systems. The window's preview and `molfocus record` both
//! put a [`MovieMoment`] in the world; then one code path says where the camera, the focus and
//! the trajectory are at that time: [`MovieSystems::Cue`] moves the trajectory's play head
//! before playback writes the atoms, and [`MovieSystems::Show`] places the camera and lens
//! after it, so that a focus on residues follows the atoms where this frame puts them.

use super::Script;
use crate::annotate::LabelSpec;
use crate::focus::Autofocus;
use crate::interact::{OrbitCamera, orbit::OrbitPose};
use crate::optics::{DofMode, Lens, LookAt};
use crate::playback::{Playback, PlaybackSystems};
use crate::render::camera::look_transform;
use crate::render::{DepthOfFieldSettings, MoleculeView};
use crate::representation::style::Representation;
use crate::scene::{AtomPosition, Molecule, MoleculeEntities, MoleculeStyle, SceneAnnotations};
use bevy::prelude::*;

/// The movie on screen and the moment of it shown.
#[derive(Resource, Clone, Debug)]
pub struct MovieMoment {
    /// What the movie shows when.
    pub script: Script,
    /// Movie time, s.
    pub time: f32,
    /// Every frame in this mode instead of the script's (`record --dof`).
    pub mode: Option<DofMode>,
    /// The lens samples of the reference and lens-mask modes.
    pub samples: MovieSamples,
}

/// The lens samples of the reference and lens-mask modes during a movie.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MovieSamples {
    /// The camera's own, refined a few a frame (the window's preview).
    Camera,
    /// This many (or each mode's default), all drawn in every frame (recording).
    EachFrame(Option<u32>),
}

/// The steps of showing a movie's moment, around trajectory playback.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MovieSystems {
    /// The trajectory's play head goes to the moment's frame.
    Cue,
    /// The camera, lens and focus go to the moment's shot.
    Show,
}

/// Shows the [`MovieMoment`] in the world, if there is one.
pub struct MoviePlayPlugin;

impl Plugin for MoviePlayPlugin {
    fn build(&self, app: &mut App) {
        app.configure_sets(
            Update,
            (MovieSystems::Cue.before(PlaybackSystems), MovieSystems::Show.after(PlaybackSystems)),
        )
        .add_systems(
            Update,
            (cue_trajectory_frame.in_set(MovieSystems::Cue), show_movie_moment.in_set(MovieSystems::Show))
                .run_if(resource_exists::<MovieMoment>),
        );
    }
}

/// The movie's clock, not the player's, moves the play head, and a movie blends between
/// trajectory frames.
fn cue_trajectory_frame(moment: Res<MovieMoment>, playback: Option<ResMut<Playback>>) {
    let Some(mut playback) = playback else { return };
    // The trajectory frame is a function of time alone; the focus does not matter for it.
    let Some(frame) = moment.script.shot(moment.time, |_| None).frame else { return };
    let position = (frame as f64 - 1.0).clamp(0.0, playback.frame_count.saturating_sub(1) as f64);
    if playback.playing || !playback.interpolate || playback.head.position != position {
        playback.playing = false;
        playback.interpolate = true;
        playback.head.position = position;
    }
}

fn show_movie_moment(
    mut commands: Commands,
    moment: Res<MovieMoment>,
    mut style: ResMut<MoleculeStyle>,
    mut keyed_style: Local<Option<Vec<String>>>,
    (mut annotations, mut keyed_labels): (ResMut<SceneAnnotations>, Local<Option<Vec<String>>>),
    molecule: Option<Res<Molecule>>,
    entities: Res<MoleculeEntities>,
    atoms: Query<&AtomPosition>,
    mut cameras: Query<
        (
            Entity,
            &mut Transform,
            &mut Projection,
            Option<&mut DepthOfFieldSettings>,
            Option<&mut OrbitCamera>,
            Option<&mut Autofocus>,
        ),
        With<MoleculeView>,
    >,
) {
    let centroid = |selected: &[u32]| {
        molecule.as_ref()?;
        let (sum, n) = selected
            .iter()
            .filter_map(|&i| entities.atoms.get(i as usize).and_then(|&e| atoms.get(e).ok()))
            .fold((Vec3::ZERO, 0usize), |(s, n), p| (s + p.0, n + 1));
        (n > 0).then(|| sum / n as f32)
    };
    let shot = moment.script.shot(moment.time, centroid);
    let mode = moment.mode.unwrap_or(shot.mode);
    // A style keyframe applies when the movie (each time it starts) reaches it, not every
    // frame; checked when the path was read, and the sizes stay the user's.
    if moment.is_added() {
        *keyed_style = None;
        *keyed_labels = None;
    }
    if let Some(texts) = shot.style.as_ref().filter(|&t| keyed_style.as_ref() != Some(t)) {
        let mut keyed = Representation { sizes: style.sizes, ..Default::default() };
        if texts.iter().all(|t| keyed.add(t).is_ok()) && keyed != style.0 {
            style.0 = keyed;
        }
        *keyed_style = shot.style.clone();
    }
    if let (Some(texts), Some(molecule)) =
        (shot.label.as_ref().filter(|&t| keyed_labels.as_ref() != Some(t)), &molecule)
    {
        let specs = texts.iter().filter_map(|t| LabelSpec::parse(t).ok());
        let labels: Vec<_> = specs.flat_map(|spec| spec.labels(&molecule.structure)).collect();
        if annotations.0.labels != labels {
            annotations.0.labels = labels;
        }
        *keyed_labels = shot.label.clone();
    }
    for (entity, mut transform, mut projection, dof, orbit, autofocus) in &mut cameras {
        let placed = look_transform(&shot.look);
        match orbit {
            // The window's camera follows its orbit (`apply_orbit_camera`): the pose is set
            // only when it moves and the transform is the orbit's own, so that a still moment
            // stays still (two roundings of one camera would alternate, and the reference
            // would restart its accumulation every frame).
            Some(mut orbit) => {
                let LookAt { eye, target, .. } = shot.look;
                let pose = OrbitPose { target, distance: eye.distance(target), rotation: placed.rotation };
                if orbit.pose() != pose {
                    orbit.set_pose(&pose);
                }
                transform.set_if_neq(orbit.transform());
            }
            None => {
                transform.set_if_neq(placed);
            }
        }
        if let Projection::Perspective(perspective) = &mut *projection {
            let fov = shot.look.fov_y_degrees.to_radians();
            if perspective.fov != fov {
                perspective.fov = fov;
            }
        }
        // The movie's focus keyframes drive the focus.
        if let Some(mut autofocus) = autofocus.filter(|a| a.enabled) {
            autofocus.enabled = false;
        }
        let settings = match (moment.samples, dof.as_deref()) {
            (MovieSamples::Camera, Some(current)) if mode == DofMode::Off => {
                // A sharp stretch keeps the camera's lens for when the movie ends.
                let lens = Lens { focus_distance: shot.lens.focus_distance, ..current.lens };
                DepthOfFieldSettings { mode, lens, ..*current }
            }
            (MovieSamples::Camera, Some(current)) => DepthOfFieldSettings { mode, lens: shot.lens, ..*current },
            (MovieSamples::Camera, None) => DepthOfFieldSettings::new(mode, shot.lens, mode.default_samples()),
            (MovieSamples::EachFrame(samples), _) => {
                DepthOfFieldSettings::new(mode, shot.lens, samples.unwrap_or(mode.default_samples()))
            }
        };
        match dof {
            Some(mut dof) => {
                dof.set_if_neq(settings);
            }
            None => {
                commands.entity(entity).insert(settings);
            }
        }
    }
}
