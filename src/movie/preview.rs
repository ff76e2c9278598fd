//! Authoring movies in the window: the path being written ([`MovieDraft`]), keyframes taken
//! from the current view, and preview: the path played through the window's own camera, lens
//! and trajectory, on the window's clock, by the same systems that record it (`play`).

use super::play::MovieSystems;
use super::{CameraPath, Focus, Keyframe, MovieMoment, MovieSamples, Script, path::PATH_VERSION};
use crate::focus::{Autofocus, SelectedAtoms};
use crate::interact::{OrbitCamera, ViewerCommand};
use crate::occlusion::OcclusionSettings;
use crate::playback::Playback;
use crate::render::DepthOfFieldSettings;
use crate::scene::{Molecule, MoleculeStyle};
use bevy::prelude::*;

/// Seconds between a new keyframe and the one before it.
const KEYFRAME_SPACING: f32 = 2.0;

/// The movie being written in the window's panel.
#[derive(Resource)]
pub struct MovieDraft {
    /// The path so far.
    pub path: CameraPath,
    /// Where the panel saves and loads.
    pub file: String,
    /// The preview: movie time, and whether it plays on (or shows that one moment).
    pub preview: Option<(f32, bool)>,
    /// What the last save, load or preview said.
    pub message: Option<String>,
}

impl Default for MovieDraft {
    fn default() -> Self {
        Self {
            path: CameraPath {
                version: PATH_VERSION,
                structure: None,
                trajectory: None,
                trajectory_rate: None,
                ambient_occlusion: None,
                keyframes: Vec::new(),
            },
            file: "movie.ron".into(),
            preview: None,
            message: None,
        }
    }
}

impl MovieDraft {
    /// Saves the draft, naming the molecule's files so that `molfocus record` finds them, and
    /// the ambient occlusion on screen so that the movie looks as the viewer does.
    pub fn save(&mut self, molecule: Option<&Molecule>, playback: Option<&Playback>, occlusion: OcclusionSettings) {
        if self.path.keyframes.len() < 2 {
            self.message = Some("a movie needs at least 2 keyframes".into());
            return;
        }
        let absolute = |p: &std::path::Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        self.path.structure = molecule.and_then(|m| m.path.as_deref()).map(absolute);
        self.path.ambient_occlusion = Some(occlusion);
        self.path.trajectory = playback.map(|p| absolute(&p.path)).filter(|t| Some(t) != self.path.structure.as_ref());
        let file = std::path::PathBuf::from(self.file.trim());
        self.message = Some(match self.path.save(&file) {
            Ok(()) => format!("saved {} keyframes to {}", self.path.keyframes.len(), file.display()),
            Err(e) => format!("{}: cannot save: {e}", file.display()),
        });
    }

    /// Replaces the draft with the path file named in the panel.
    pub fn load(&mut self) {
        match CameraPath::load(std::path::Path::new(self.file.trim())) {
            Ok(path) => {
                self.message = Some(format!("loaded {} keyframes", path.keyframes.len()));
                self.path = path;
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }
}

/// Movie authoring in the window: keyframes from the view, preview, save and load.
pub struct MoviePlugin;

impl Plugin for MoviePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<MovieDraft>().add_systems(
            Update,
            (add_keyframe_on_request, preview_movie)
                .chain()
                .after(crate::interact::commands::keyboard_shortcuts)
                .before(MovieSystems::Cue),
        );
    }
}

/// The view as a keyframe: camera, lens, mode, the focus autofocus is following (the typed
/// selection) or the lens's distance, the trajectory frame on screen, and the styles.
fn keyframe_from_view(
    transform: &GlobalTransform,
    orbit: &OrbitCamera,
    projection: &Projection,
    dof: &DepthOfFieldSettings,
    autofocus: Option<&Autofocus>,
    selected: &SelectedAtoms,
    (frame, style): (Option<f32>, Option<Vec<String>>),
    time: f32,
) -> Keyframe {
    let fov = match projection {
        Projection::Perspective(p) => p.fov.to_degrees(),
        _ => 40.0,
    };
    let focus = match (&selected.selection, autofocus.is_some_and(|a| a.enabled)) {
        (Some(selection), true) => Focus::Residues(selection.to_string()),
        _ => Focus::Distance(dof.lens.focus_distance),
    };
    Keyframe {
        time,
        eye: transform.translation(),
        target: orbit.target,
        up: transform.up().as_vec3(),
        fov,
        focus: Some(focus),
        aperture: Some(dof.lens.aperture_radius),
        f_number: None,
        dof: Some(dof.mode),
        frame,
        style,
        label: None,
        easing: Default::default(),
    }
}

fn add_keyframe_on_request(
    mut requests: MessageReader<ViewerCommand>,
    mut draft: ResMut<MovieDraft>,
    selected: Option<Res<SelectedAtoms>>,
    playback: Option<Res<Playback>>,
    style: Option<Res<MoleculeStyle>>,
    cameras: Query<(&GlobalTransform, &OrbitCamera, &Projection, &DepthOfFieldSettings, Option<&Autofocus>)>,
) {
    if !requests.read().any(|r| *r == ViewerCommand::AddKeyframe) {
        return;
    }
    let Some((transform, orbit, projection, dof, autofocus)) = cameras.iter().next() else { return };
    let time = draft.path.keyframes.last().map_or(0.0, |k| k.time + KEYFRAME_SPACING);
    let frame = playback.and_then(|p| p.shown).map(|(a, _, _)| a as f32 + 1.0);
    let selected = selected.map(|s| s.clone()).unwrap_or_default();
    let style = style.map(|s| s.texts());
    let key = keyframe_from_view(transform, orbit, projection, dof, autofocus, &selected, (frame, style), time);
    draft.path.keyframes.push(key);
    draft.message = None;
}

/// Plays the draft through the window's camera while the preview runs: the moment shown is
/// the draft's at the preview's time, and the shared movie systems (`play`) do the rest.
fn preview_movie(
    mut commands: Commands,
    time: Res<Time>,
    mut draft: ResMut<MovieDraft>,
    molecule: Option<Res<Molecule>>,
    shown: Option<Res<MovieMoment>>,
) {
    let Some((t, playing)) = draft.preview else {
        if shown.is_some() {
            commands.remove_resource::<MovieMoment>();
        }
        return;
    };
    let draft = &mut *draft;
    if draft.path.keyframes.len() < 2 || draft.path.keyframes.windows(2).any(|w| w[1].time <= w[0].time) {
        draft.preview = None;
        draft.message = Some("a preview needs 2 or more keyframes at increasing times".into());
        return;
    }
    let Some(molecule) = molecule else { return };
    // Resolved each frame: the draft and the molecule may change while it plays.
    let focus = match draft.path.focus_atoms(&molecule.structure) {
        Ok(focus) => focus,
        Err(e) => {
            (draft.preview, draft.message) = (None, Some(e));
            return;
        }
    };
    let script = Script::Path { path: draft.path.clone(), focus };
    commands.insert_resource(MovieMoment { script, time: t, mode: None, samples: MovieSamples::Camera });
    let next = t + time.delta_secs();
    draft.preview = (playing && next <= draft.path.duration()).then_some((next, true));
}
