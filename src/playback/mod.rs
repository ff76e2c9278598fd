//! Trajectory playback, in the window and in recorded movies: a trajectory opens on a
//! background thread, a decoder thread ([`FrameStream`]) reads the frames around the play
//! head ahead of time, and applying a frame writes the atoms' positions in place (no entity
//! churn; the renderer then uploads only the sphere buffer). Autofocus reads the atoms as
//! they are, so the focal plane follows the selection as it moves, through the same focus
//! pull.

pub mod clock;

pub use clock::{PlayHead, PlayMode};

use crate::interact::ViewerCommand;
use crate::interact::orbit::FrameAtoms;
use crate::scene::{AtomIndex, AtomPosition, AtomRevision, LoadProblem, Molecule};
use crate::trajectory::{FrameStream, TrajectoryError, open_in_background};
use bevy::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::mpsc::Receiver;

/// Asks for a trajectory to be played over the molecule on screen.
#[derive(Message, Clone, Debug)]
pub struct OpenTrajectory(pub PathBuf);

/// The trajectory being opened (its frame index built) off the main thread.
#[derive(Resource)]
pub struct OpeningTrajectory(Mutex<Receiver<Result<FrameStream, TrajectoryError>>>);

/// The trajectory on screen: its frames, the play head and how it moves.
#[derive(Resource)]
pub struct Playback {
    stream: Mutex<FrameStream>,
    /// Frames in the trajectory.
    pub frame_count: usize,
    /// The trajectory file.
    pub path: PathBuf,
    /// What the reader tolerated when opening it.
    pub warnings: Vec<String>,
    /// Frames that could not be decoded (they are skipped; playback goes on).
    pub errors: Vec<String>,
    /// Where playback is.
    pub head: PlayHead,
    /// Whether the head moves on its own.
    pub playing: bool,
    /// Playback speed, trajectory frames per second.
    pub frames_per_second: f32,
    /// What happens at the ends.
    pub mode: PlayMode,
    /// Blend between frames for smooth slow motion.
    pub interpolate: bool,
    /// The frames on screen (a, b, t) and the time of `a`, ps.
    pub shown: Option<(usize, usize, f32)>,
    /// The simulation time of frame `a`, ps, where the file records it.
    pub time_ps: Option<f32>,
}

/// Frames decoded ahead of the play head in its direction.
const PREFETCH: usize = 6;

impl Playback {
    /// Playback of this stream, paused at its first frame.
    pub fn new(stream: FrameStream) -> Self {
        Self {
            frame_count: stream.frame_count,
            path: stream.path.clone(),
            warnings: stream.warnings.clone(),
            stream: Mutex::new(stream),
            errors: Vec::new(),
            head: PlayHead::default(),
            playing: false,
            frames_per_second: 10.0,
            mode: PlayMode::Loop,
            interpolate: false,
            shown: None,
            time_ps: None,
        }
    }

    /// The frames under the play head: `(a, b, t)` shows `a + t (b - a)`.
    fn under_head(&self) -> (usize, usize, f32) {
        self.head.frames(self.frame_count, self.mode, self.interpolate)
    }

    /// Whether the atoms show the frame under the play head.
    pub fn shows_head(&self) -> bool {
        self.shown == Some(self.under_head())
    }

    /// Waits (up to `timeout`) until the frames under the play head are decoded, so that the
    /// next update shows them: for headless renders, which must not race the decoder. A frame
    /// that cannot be read is an error naming it.
    pub fn wait_for_head(&mut self, timeout: std::time::Duration) -> Result<(), TrajectoryError> {
        let (a, b, _) = self.under_head();
        let stream = self.stream.get_mut().unwrap_or_else(|e| e.into_inner());
        stream.wait_for(a, timeout)?;
        stream.wait_for(b, timeout)?;
        Ok(())
    }

    /// The frames to decode now, most urgent first: what is shown, then ahead of the head.
    fn wanted(&self) -> Vec<usize> {
        let n = self.frame_count;
        let (a, b, _) = self.under_head();
        let mut wanted = vec![a, b];
        let mut ahead = self.head;
        for _ in 0..PREFETCH {
            ahead.step(ahead.direction as i64, n, self.mode);
            wanted.push(ahead.position as usize);
        }
        wanted.dedup();
        wanted
    }
}

/// The systems that move the play head and write its frame into the atoms.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PlaybackSystems;

/// Playing a trajectory put in the world as [`Playback`]: the window and the offline
/// recorder alike.
pub struct PlaybackPlugin;

impl Plugin for PlaybackPlugin {
    fn build(&self, app: &mut App) {
        // The messages it reads and writes, should the window's input plugins be absent.
        app.add_message::<ViewerCommand>().add_message::<FrameAtoms>().add_systems(
            Update,
            (forget_trajectory_of_old_molecule, playback_commands, advance_play_head, apply_trajectory_frame)
                .chain()
                .in_set(PlaybackSystems),
        );
    }
}

/// The window's way in: trajectories opened on request (a file dropped or named on the
/// command line) and the models of a multi-model structure, off the main thread.
pub struct OpenTrajectoriesPlugin;

impl Plugin for OpenTrajectoriesPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<OpenTrajectory>().add_systems(
            Update,
            (play_models_of_new_molecule, start_opening_trajectories, finish_opening_trajectory)
                .chain()
                .before(PlaybackSystems),
        );
    }
}

/// A multi-model PDB or multi-frame GRO file is its own trajectory.
fn play_models_of_new_molecule(molecule: Option<Res<Molecule>>, mut open: MessageWriter<OpenTrajectory>) {
    let Some(molecule) = molecule.filter(|m| m.is_changed()) else { return };
    if let (true, Some(path)) = (molecule.structure.model_count > 1, &molecule.path) {
        open.write(OpenTrajectory(path.clone()));
    }
}

fn forget_trajectory_of_old_molecule(
    mut commands: Commands,
    molecule: Option<Res<Molecule>>,
    playback: Option<Res<Playback>>,
) {
    if molecule.is_some_and(|m| m.is_changed() && !m.is_added()) && playback.is_some() {
        commands.remove_resource::<Playback>();
    }
}

fn start_opening_trajectories(
    mut commands: Commands,
    mut requests: MessageReader<OpenTrajectory>,
    molecule: Option<Res<Molecule>>,
    mut problem: ResMut<LoadProblem>,
) {
    let requests: Vec<PathBuf> = requests.read().map(|r| r.0.clone()).collect();
    let Some(last) = requests.last() else { return };
    let Some(molecule) = &molecule else {
        problem.0 = Some(format!("{}: open a structure before its trajectory", last.display()));
        return;
    };
    // A trajectory the user named wins over the models of the structure file itself.
    let own = molecule.path.as_ref();
    let chosen = requests.iter().rev().find(|p| Some(*p) != own).unwrap_or(last);
    // Frames come out as the molecule's `--pbc` shows them.
    let (molecule, chosen) = ((**molecule).clone(), chosen.clone());
    let receiver = open_in_background(move || molecule.open_trajectory(&chosen));
    commands.insert_resource(OpeningTrajectory(Mutex::new(receiver)));
}

fn finish_opening_trajectory(
    mut commands: Commands,
    opening: Option<ResMut<OpeningTrajectory>>,
    mut problem: ResMut<LoadProblem>,
) {
    let Some(mut opening) = opening else { return };
    let result = match opening.0.get_mut().unwrap_or_else(|e| e.into_inner()).try_recv() {
        Ok(result) => result,
        Err(std::sync::mpsc::TryRecvError::Empty) => return,
        Err(std::sync::mpsc::TryRecvError::Disconnected) => {
            Err(TrajectoryError::File { path: PathBuf::new(), message: "the trajectory opener stopped".into() })
        }
    };
    commands.remove_resource::<OpeningTrajectory>();
    match result {
        Ok(stream) => {
            for warning in &stream.warnings {
                warn!("{warning}");
            }
            info!("trajectory {}: {} frames", stream.path.display(), stream.frame_count);
            commands.insert_resource(Playback::new(stream));
        }
        Err(error) => {
            error!("{error}");
            problem.0 = Some(error.to_string());
        }
    }
}

fn playback_commands(mut requests: MessageReader<ViewerCommand>, playback: Option<ResMut<Playback>>) {
    let Some(mut playback) = playback else {
        requests.clear();
        return;
    };
    let (n, mode) = (playback.frame_count, playback.mode);
    for request in requests.read() {
        match request {
            ViewerCommand::PlayPause => playback.playing = !playback.playing,
            ViewerCommand::StepForward | ViewerCommand::StepBack => {
                playback.playing = false;
                let by = if *request == ViewerCommand::StepForward { 1 } else { -1 };
                playback.head.step(by, n, mode);
            }
            ViewerCommand::FirstFrame => playback.head.position = 0.0,
            ViewerCommand::LastFrame => playback.head.position = n.saturating_sub(1) as f64,
            _ => {}
        }
    }
}

fn advance_play_head(time: Res<Time>, playback: Option<ResMut<Playback>>) {
    let Some(mut playback) = playback.filter(|p| p.playing) else { return };
    let frames = time.delta_secs_f64() * playback.frames_per_second as f64;
    let (n, mode) = (playback.frame_count, playback.mode);
    let still = playback.head.advance(frames, n, mode);
    if !still {
        playback.playing = false;
    }
}

/// Writes the frame under the play head (blended if asked) into the atoms' positions, once
/// its frames are decoded; until then the previous frame stays on screen.
fn apply_trajectory_frame(
    playback: Option<ResMut<Playback>>,
    mut atoms: Query<(&AtomIndex, &mut AtomPosition)>,
    mut revision: ResMut<AtomRevision>,
    mut reframe: MessageWriter<FrameAtoms>,
) {
    let Some(mut playback) = playback else { return };
    let playback = &mut *playback;
    let wanted = playback.wanted();
    let shown = playback.under_head();
    let stream = playback.stream.get_mut().unwrap_or_else(|e| e.into_inner());
    stream.want(&wanted);
    for error in stream.receive() {
        error!("{error}");
        playback.errors.push(error.to_string());
    }
    // Before the molecule's atoms are spawned there is nothing to write the frame into.
    if playback.shown == Some(shown) || atoms.is_empty() {
        return;
    }
    let (a, b, t) = shown;
    let (Some(first), Some(second)) = (stream.get(a), stream.get(b)) else { return };
    let (from, to) = (&first.positions, &second.positions);
    atoms.par_iter_mut().for_each(|(index, mut position)| {
        let i = index.0 as usize;
        if let (Some(&p), Some(&q)) = (from.get(i), to.get(i)) {
            position.0 = if t == 0.0 { p } else { p.lerp(q, t) };
        }
    });
    playback.time_ps = first.info.time_ps;
    // Trajectories are often centred or aligned differently from their topology file: the
    // first frame shown is framed afresh.
    if playback.shown.is_none() {
        reframe.write(FrameAtoms);
    }
    playback.shown = Some(shown);
    revision.geometry += 1;
}
