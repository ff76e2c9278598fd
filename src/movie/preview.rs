//! Authoring movies in the window: the path being written ([`MovieDraft`]), keyframes taken
//! from the current view, and preview: the path played through the window's own camera, lens
//! and trajectory, on the window's clock.

use super::{CameraPath, Focus, Keyframe, path::PATH_VERSION};
use crate::focus::{Autofocus, SelectedResidues};
use crate::interact::{OrbitCamera, ViewerCommand, orbit::OrbitPose};
use crate::occlusion::OcclusionSettings;
use crate::optics::LookAt;
use crate::playback::Playback;
use crate::render::DepthOfFieldSettings;
use crate::scene::{AtomPosition, Molecule, MoleculeEntities};
use bevy::prelude::*;

/// Seconds between a new keyframe and the one before it.
const KEYFRAME_SPACING: f32 = 2.0;

#[derive(Resource)]
pub struct MovieDraft {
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

pub struct MoviePlugin;

impl Plugin for MoviePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<MovieDraft>().add_systems(
            Update,
            (add_keyframe_on_request, preview_movie).chain().after(crate::interact::commands::keyboard_shortcuts),
        );
    }
}

/// The view as a keyframe: camera, lens, mode, the focus autofocus is following (the typed
/// selection) or the lens's distance, and the trajectory frame on screen.
fn keyframe_from_view(
    transform: &GlobalTransform,
    orbit: &OrbitCamera,
    projection: &Projection,
    dof: &DepthOfFieldSettings,
    autofocus: Option<&Autofocus>,
    selected: &SelectedResidues,
    frame: Option<f32>,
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
        easing: Default::default(),
    }
}

fn add_keyframe_on_request(
    mut requests: MessageReader<ViewerCommand>,
    mut draft: ResMut<MovieDraft>,
    selected: Option<Res<SelectedResidues>>,
    playback: Option<Res<Playback>>,
    cameras: Query<(&GlobalTransform, &OrbitCamera, &Projection, &DepthOfFieldSettings, Option<&Autofocus>)>,
) {
    if !requests.read().any(|r| *r == ViewerCommand::AddKeyframe) {
        return;
    }
    let Some((transform, orbit, projection, dof, autofocus)) = cameras.iter().next() else { return };
    let time = draft.path.keyframes.last().map_or(0.0, |k| k.time + KEYFRAME_SPACING);
    let frame = playback.and_then(|p| p.shown).map(|(a, _, _)| a as f32 + 1.0);
    let selected = selected.map(|s| s.clone()).unwrap_or_default();
    let key = keyframe_from_view(transform, orbit, projection, dof, autofocus, &selected, frame, time);
    draft.path.keyframes.push(key);
    draft.message = None;
}

/// Plays the draft through the window's camera while the preview runs.
fn preview_movie(
    time: Res<Time>,
    mut draft: ResMut<MovieDraft>,
    molecule: Option<Res<Molecule>>,
    entities: Res<MoleculeEntities>,
    atoms: Query<&AtomPosition>,
    playback: Option<ResMut<Playback>>,
    mut cameras: Query<(&mut OrbitCamera, &mut DepthOfFieldSettings, Option<&mut Autofocus>)>,
) {
    let Some((t, playing)) = draft.preview else { return };
    let draft = &mut *draft;
    if draft.path.keyframes.len() < 2 || draft.path.keyframes.windows(2).any(|w| w[1].time <= w[0].time) {
        draft.preview = None;
        draft.message = Some("a preview needs 2 or more keyframes at increasing times".into());
        return;
    }
    let Some(molecule) = molecule else { return };
    let focus = match draft.path.focus_residues(&molecule.structure) {
        Ok(focus) => focus,
        Err(e) => {
            (draft.preview, draft.message) = (None, Some(e));
            return;
        }
    };
    let structure = &molecule.structure;
    let centroid = |key: usize| {
        let residues = focus[key].as_ref()?;
        let indices = residues.iter().flat_map(|&r| structure.residues[r as usize].atoms.clone());
        let (sum, n) = indices
            .filter_map(|i| entities.atoms.get(i as usize).and_then(|&e| atoms.get(e).ok()))
            .fold((Vec3::ZERO, 0usize), |(s, n), p| (s + p.0, n + 1));
        (n > 0).then(|| sum / n as f32)
    };
    let shot = draft.path.shot(t, centroid);
    for (mut orbit, mut dof, autofocus) in &mut cameras {
        let LookAt { eye, target, up, .. } = shot.look;
        let rotation = Transform::from_translation(eye).looking_at(target, up).rotation;
        orbit.set_pose(&OrbitPose { target, distance: eye.distance(target), rotation });
        // A sharp stretch of the movie keeps the window's lens for when the preview ends.
        if shot.mode == crate::render::DofMode::Off {
            (dof.lens.focus_distance, dof.mode) = (shot.lens.focus_distance, shot.mode);
        } else {
            (dof.lens, dof.mode) = (shot.lens, shot.mode);
        }
        if let Some(mut autofocus) = autofocus {
            autofocus.enabled = false;
        }
    }
    if let (Some(frame), Some(mut playback)) = (shot.frame, playback) {
        playback.playing = false;
        playback.head.position = (frame as f64 - 1.0).clamp(0.0, playback.frame_count.saturating_sub(1) as f64);
    }
    let next = t + time.delta_secs();
    draft.preview = (playing && next <= draft.path.duration()).then_some((next, true));
}
