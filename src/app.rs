//! The interactive viewer: a window, the molecule plugins, camera control and the panel.

pub mod state_file;

use crate::annotate::AnnotationSpecs;
use crate::focus::{Autofocus, FocusPlugin, SelectedAtoms};
use crate::interact::{InteractPlugin, OrbitCamera};
use crate::movie::preview::MoviePlugin;
use crate::occlusion::OcclusionSettings;
use crate::optics::{DEFAULT_FOV_Y_DEGREES, Lens, LookAt, Outline, VIEWER_F_NUMBER};
use crate::pbc::PbcMode;
use crate::playback::{OpenTrajectoriesPlugin, OpenTrajectory, Playback};
use crate::render::camera::molecule_camera;
use crate::render::{DepthOfFieldSettings, DofMode, DrawnFrames, MoleculeView, Shading};
use crate::representation::style::Representation;
use crate::scene::{
    AmbientOcclusion, ColorScheme, Coloring, LoadProblem, Molecule, MoleculeStyle, OpeningLook, PbcChoice,
    PendingDistance, SceneAnnotations, WorkTiming,
};
use crate::secondary::SecondarySource;
use crate::selection::Selection;
use crate::structure::{self, LoadError};
use crate::ui::{OpenFile, PanelHidden, UiPlugin};
use bevy::ecs::system::ScheduleSystem;
use bevy::prelude::*;
use bevy::render::view::screenshot::{self, ScreenshotCaptured};
use bevy::window::WindowResolution;
use bevy_egui::EguiPlugin;
use state_file::{StateFile, write_state_file};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// The molecule shown when no file is given: adenylate kinase, open state (PDB 4AKE).
pub const DEFAULT_MOLECULE: (&str, &[u8]) = ("adk_open.pdb", include_bytes!("../assets/adk_open.pdb"));

const BACKGROUND: [u8; 3] = [18, 20, 24];

/// How the viewer starts: what `molfocus view` was asked for.
pub struct ViewerOptions {
    /// The structure file to open (none: the embedded default molecule).
    pub file: Option<PathBuf>,
    /// Save a screenshot here once the molecule has been drawn, then exit.
    pub screenshot: Option<Screenshot>,
    /// Labels and distances to draw over the first molecule.
    pub annotations: AnnotationSpecs,
    /// The depth-of-field mode to open with.
    pub dof: DofMode,
    /// Aperture radius to start with, Å (default [`VIEWER_F_NUMBER`]).
    pub aperture: Option<f32>,
    /// Residues to select once the molecule is loaded (the focus pulls to them).
    pub select: Option<Selection>,
    /// Where every opened molecule's secondary structure comes from.
    pub secondary: SecondarySource,
    /// Whether it is assigned afresh for every trajectory frame.
    pub secondary_per_frame: bool,
    /// How every opened molecule is shown across its periodic box.
    pub pbc: PbcMode,
    /// Whether the focal-plane overlay starts on.
    pub show_focal_plane: bool,
    /// Whether outlines start on.
    pub outline: bool,
    /// Report the viewer's state to this file whenever it changes (`state_file`).
    pub state_file: Option<PathBuf>,
    /// A trajectory of the structure to play.
    pub trajectory: Option<PathBuf>,
    /// Ambient occlusion to start with.
    pub occlusion: OcclusionSettings,
    /// Styles to start with.
    pub style: Representation,
    /// Whether each molecule opens in its own look ([`Representation::opening`]) rather than in
    /// `style` (no `--style` given).
    pub opening_look: bool,
}

/// A screenshot to save once the molecule is drawn.
pub struct Screenshot {
    /// The PNG.
    pub path: PathBuf,
    /// With the panel, as the window shows it; without, the 3D view alone, framed for the
    /// whole window (the panel is not shown).
    pub with_ui: bool,
}

/// Opens the window and runs the viewer until it is closed.
pub fn run_viewer(options: ViewerOptions) -> AppExit {
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: "molfocus".into(),
            resolution: WindowResolution::new(1280, 720),
            ..default()
        }),
        ..default()
    }))
    .add_plugins(EguiPlugin::default())
    .add_plugins((crate::MolfocusPlugins, FocusPlugin, InteractPlugin, OpenTrajectoriesPlugin, MoviePlugin, UiPlugin))
    .insert_resource(AmbientOcclusion(options.occlusion))
    .insert_resource(MoleculeStyle(options.style))
    .insert_resource(Coloring(ColorScheme::Auto))
    .insert_resource(OpeningLook(options.opening_look))
    .insert_resource(SecondaryChoice(options.secondary))
    .insert_resource(PbcChoice(options.pbc))
    .insert_resource(crate::scene::SecondaryPerFrame(options.secondary_per_frame))
    .insert_resource(WorkTiming::Background)
    .insert_resource(InitialView {
        mode: options.dof,
        aperture: options.aperture,
        focal_plane: options.show_focal_plane,
        outline: options.outline,
    })
    .add_systems(Startup, spawn_viewer_camera)
    .add_systems(Update, (reopen_in_new_pbc_mode, open_requested_files, reopen_trajectory, set_window_title).chain());
    if let Some(selection) = options.select {
        once_molecule_loaded(&mut app, InitialSelection(selection), select_initially);
    }
    if !options.annotations.labels.is_empty() || !options.annotations.distances.is_empty() {
        once_molecule_loaded(&mut app, InitialAnnotations(options.annotations), annotate_initially);
    }
    if let Some(path) = options.trajectory {
        once_molecule_loaded(&mut app, InitialTrajectory(path), open_initial_trajectory);
    }
    if let Some(path) = options.state_file {
        app.insert_resource(StateFile { path, written: String::new() }).add_systems(Last, write_state_file);
    }
    match options.file {
        Some(path) => {
            app.world_mut().write_message(OpenFile(path));
        }
        None => {
            let (name, bytes) = DEFAULT_MOLECULE;
            let loaded = structure::load_bytes(name, bytes).expect("the embedded molecule loads");
            // The embedded molecule states no box: --pbc leaves it as it is.
            app.insert_resource(Molecule::new(name, loaded).with_secondary(options.secondary));
        }
    }
    if let Some(Screenshot { path, with_ui }) = options.screenshot {
        app.insert_resource(ScreenshotRequest { path, taken: false })
            .insert_resource(PanelHidden(!with_ui))
            .add_systems(Update, screenshot_when_drawn);
    }
    app.run()
}

#[derive(Resource)]
struct InitialView {
    mode: DofMode,
    aperture: Option<f32>,
    focal_plane: bool,
    outline: bool,
}

fn spawn_viewer_camera(mut commands: Commands, initial: Res<InitialView>) {
    let look = LookAt { eye: Vec3::Z * 100.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: DEFAULT_FOV_Y_DEGREES };
    let mut lens = Lens::from_f_number(100.0, VIEWER_F_NUMBER, look.fov_y_degrees);
    lens.aperture_radius = initial.aperture.unwrap_or(lens.aperture_radius);
    // The focus distance follows the framing of the molecule (orbit.rs).
    let samples = initial.mode.default_samples();
    let dof = DepthOfFieldSettings { mode: initial.mode, lens, samples, samples_per_frame: 4 };
    let mut camera = commands.spawn((
        molecule_camera(&look, Shading::Lit, BACKGROUND),
        OrbitCamera::from_look_at(&look),
        dof,
        Autofocus::default(),
    ));
    let (focal_plane, outline) = (initial.focal_plane, initial.outline);
    camera.entry::<MoleculeView>().and_modify(move |mut v| {
        v.show_focal_plane = focal_plane;
        v.outline = outline.then_some(Outline::DEFAULT);
    });
}

/// Runs `system` once the first molecule has loaded; the system removes `start` when done.
fn once_molecule_loaded<R: Resource, M>(app: &mut App, start: R, system: impl IntoScheduleConfigs<ScheduleSystem, M>) {
    app.insert_resource(start).add_systems(
        Update,
        system.after(open_requested_files).run_if(resource_exists::<Molecule>.and_then(resource_exists::<R>)),
    );
}

#[derive(Resource)]
struct InitialTrajectory(PathBuf);

fn open_initial_trajectory(
    mut commands: Commands,
    initial: Res<InitialTrajectory>,
    mut open: MessageWriter<OpenTrajectory>,
) {
    open.write(OpenTrajectory(initial.0.clone()));
    commands.remove_resource::<InitialTrajectory>();
}

#[derive(Resource)]
struct InitialAnnotations(AnnotationSpecs);

/// Draws `--label` and `--distance` over the first molecule that loads; a distance whose end
/// names nothing there is shown as the problem, a label that names nothing as a warning.
fn annotate_initially(
    mut commands: Commands,
    initial: Res<InitialAnnotations>,
    molecule: Res<Molecule>,
    mut annotations: ResMut<SceneAnnotations>,
    mut problem: ResMut<LoadProblem>,
) {
    match initial.0.resolve(&molecule.structure) {
        Ok((resolved, warnings)) => {
            warnings.iter().for_each(|w| warn!("{w}"));
            annotations.0 = resolved;
        }
        Err(e) => {
            error!("{e}");
            problem.0 = Some(e);
        }
    }
    commands.remove_resource::<InitialAnnotations>();
}

#[derive(Resource)]
struct InitialSelection(Selection);

/// Selects `--select` in the first molecule that loads; a selection that names nothing there
/// is shown as the problem.
fn select_initially(
    mut commands: Commands,
    initial: Res<InitialSelection>,
    molecule: Res<Molecule>,
    mut selected: ResMut<SelectedAtoms>,
    mut problem: ResMut<LoadProblem>,
) {
    match SelectedAtoms::typed(&molecule.structure, initial.0.clone()) {
        Ok(selection) => *selected = selection,
        Err(e) => {
            error!("--select {}: {e}", initial.0);
            problem.0 = Some(format!("--select {}: {e}", initial.0));
        }
    }
    commands.remove_resource::<InitialSelection>();
}

/// Where the viewer takes every opened molecule's secondary structure from (`--ss`).
#[derive(Resource, Clone, Copy)]
struct SecondaryChoice(SecondarySource);

/// A new `--pbc` mode opens the molecule on screen again in it, and the trajectory it plays
/// once the molecule is back (a file's own models reopen with it).
fn reopen_in_new_pbc_mode(
    mut commands: Commands,
    pbc: Res<PbcChoice>,
    molecule: Option<Res<Molecule>>,
    playback: Option<Res<Playback>>,
    mut open: MessageWriter<OpenFile>,
) {
    if !pbc.is_changed() || pbc.is_added() {
        return;
    }
    let Some(path) = molecule.and_then(|m| m.path.clone()) else { return };
    if let Some(playback) = playback.filter(|p| p.path != path) {
        commands.insert_resource(TrajectoryToReopen(playback.path.clone()));
    }
    open.write(OpenFile(path));
}

/// The trajectory to open again over the molecule once it is back in its new `--pbc` mode.
#[derive(Resource)]
struct TrajectoryToReopen(PathBuf);

fn reopen_trajectory(
    mut commands: Commands,
    reopen: Option<Res<TrajectoryToReopen>>,
    molecule: Option<Res<Molecule>>,
    mut open: MessageWriter<OpenTrajectory>,
) {
    if let (Some(reopen), true) = (reopen, molecule.is_some_and(|m| m.is_changed())) {
        open.write(OpenTrajectory(reopen.0.clone()));
        commands.remove_resource::<TrajectoryToReopen>();
    }
}

/// Loads files asked for in the panel or dropped on the window. A file that fails keeps the
/// current molecule on screen and shows why.
fn open_requested_files(
    mut commands: Commands,
    mut requests: MessageReader<OpenFile>,
    mut drops: MessageReader<FileDragAndDrop>,
    mut problem: ResMut<LoadProblem>,
    secondary: Res<SecondaryChoice>,
    pbc: Res<PbcChoice>,
    current: Option<Res<Molecule>>,
    (mut annotations, mut pending): (ResMut<SceneAnnotations>, ResMut<PendingDistance>),
) {
    let dropped = drops.read().filter_map(|d| match d {
        FileDragAndDrop::DroppedFile { path_buf, .. } => Some(path_buf.clone()),
        _ => None,
    });
    let paths: Vec<PathBuf> = requests.read().map(|r| r.0.clone()).chain(dropped).collect();
    for path in paths {
        let loaded = load(&path).map_err(|e| e.to_string());
        match loaded.and_then(|m| m.with_pbc(&pbc.0)).map(|m| m.with_secondary(secondary.0)) {
            Ok(mut molecule) => {
                molecule.warnings.extend(molecule.take_pbc_note());
                for warning in &molecule.warnings {
                    warn!("{warning}");
                }
                // Labels and distances name atoms by index: another structure's are not these.
                if current.as_ref().is_none_or(|c| c.structure.atoms.len() != molecule.structure.atoms.len()) {
                    *annotations = SceneAnnotations::default();
                    *pending = PendingDistance::default();
                }
                commands.insert_resource(molecule);
                problem.0 = None;
            }
            Err(error) => {
                error!("{error}");
                problem.0 = Some(error.to_string());
            }
        }
    }
}

fn load(path: &Path) -> Result<Molecule, LoadError> {
    let loaded = structure::load_path(path)?;
    let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    Ok(Molecule::new(name, loaded).with_path(path))
}

fn set_window_title(molecule: Option<Res<Molecule>>, mut windows: Query<&mut Window>) {
    let Some(molecule) = molecule.filter(|m| m.is_changed()) else { return };
    for mut window in &mut windows {
        window.title = format!("molfocus — {}", molecule.name);
    }
}

#[derive(Resource)]
struct ScreenshotRequest {
    path: PathBuf,
    taken: bool,
}

/// Frames the window must have shown atoms before the screenshot (the UI's pipelines compile
/// asynchronously too and need a few frames more).
const DRAWN_FRAMES_BEFORE_SCREENSHOT: u64 = 30;
/// Without atoms to draw (a file that failed to load), the screenshot waits this many frames.
const FRAMES_BEFORE_SCREENSHOT_WITHOUT_ATOMS: u32 = 150;

fn screenshot_when_drawn(
    mut commands: Commands,
    mut request: ResMut<ScreenshotRequest>,
    drawn: Res<DrawnFrames>,
    problem: Res<LoadProblem>,
    mut frames: Local<u32>,
) {
    *frames += 1;
    let atoms_shown = drawn.0.load(Ordering::Relaxed) >= DRAWN_FRAMES_BEFORE_SCREENSHOT;
    let nothing_to_draw = problem.0.is_some() && *frames >= FRAMES_BEFORE_SCREENSHOT_WITHOUT_ATOMS;
    if request.taken || !(atoms_shown || nothing_to_draw) {
        return;
    }
    request.taken = true;
    let path = request.path.clone();
    commands.spawn(screenshot::Screenshot::primary_window()).observe(
        move |captured: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
            let saved = captured
                .image
                .clone()
                .try_into_dynamic()
                .map_err(|e| e.to_string())
                .and_then(|image| image.to_rgb8().save(&path).map_err(|e| e.to_string()));
            match saved {
                Ok(()) => {
                    info!("screenshot saved to {}", path.display());
                    exit.write(AppExit::Success);
                }
                Err(e) => {
                    error!("could not save the screenshot to {}: {e}", path.display());
                    exit.write(AppExit::error());
                }
            }
        },
    );
}
