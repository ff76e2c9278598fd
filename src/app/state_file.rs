//! `molfocus --state-file PATH`: the viewer writes what it shows (selection, hovered atom,
//! focus, camera, trajectory frame, labels and distances) to a small `key value` text file whenever that changes, so that scripts and
//! the end-to-end test can watch the real app react to real input events.

use crate::focus::{Autofocus, SelectedAtoms};
use crate::interact::{HoveredAtom, OrbitCamera, ViewInset};
use crate::movie::preview::MovieDraft;
use crate::playback::Playback;
use crate::render::{DepthOfFieldSettings, DrawnFrames, MoleculeView};
use crate::scene::{AtomPositions, SceneAnnotations};
use bevy::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::Ordering;

/// Frames with atoms drawn before the viewer reports itself ready for input.
pub const READY_AFTER_DRAWN_FRAMES: u64 = 30;

/// Where the viewer reports its state, and what it wrote last.
#[derive(Resource)]
pub struct StateFile {
    /// The file.
    pub path: PathBuf,
    /// The last text written (the file is rewritten only when it changes).
    pub written: String,
}

fn or_dash<T: std::fmt::Display>(value: Option<T>) -> String {
    value.map_or_else(|| "-".to_string(), |v| v.to_string())
}

/// Writes the viewer's state to the file whenever it changed (the window tests read it).
pub fn write_state_file(
    mut file: ResMut<StateFile>,
    drawn: Res<DrawnFrames>,
    hovered: Res<HoveredAtom>,
    selected: Res<SelectedAtoms>,
    playback: Option<Res<Playback>>,
    movie: Option<Res<MovieDraft>>,
    cameras: Query<(&DepthOfFieldSettings, &MoleculeView, Option<&Autofocus>, Option<&OrbitCamera>)>,
    inset: Res<ViewInset>,
    (annotations, positions): (Res<SceneAnnotations>, AtomPositions),
) {
    let mut text = String::new();
    let ready = drawn.0.load(Ordering::Relaxed) >= READY_AFTER_DRAWN_FRAMES;
    let residues: Vec<String> = selected.residues.iter().map(u32::to_string).collect();
    let _ = writeln!(text, "ready {ready}");
    let _ = writeln!(text, "hovered {}", or_dash(hovered.0));
    let _ = writeln!(text, "view_inset {:.1}", inset.left);
    let _ = writeln!(text, "labels {}", annotations.0.labels.len());
    let position = |i: u32| positions.get(i).unwrap_or(Vec3::NAN);
    let lengths: Vec<String> = annotations.0.distances.iter().map(|d| format!("{:.3}", d.length(position))).collect();
    let _ = writeln!(text, "distances {}", if lengths.is_empty() { "-".into() } else { lengths.join(",") });
    let _ = writeln!(text, "selection {}", or_dash(selected.selection.as_ref()));
    let _ = writeln!(text, "residues {}", if residues.is_empty() { "-".into() } else { residues.join(",") });
    if let Some(movie) = &movie {
        let _ = writeln!(text, "movie_keyframes {}", movie.path.keyframes.len());
    }
    if let Some(p) = &playback {
        let frame = p.shown.map(|(a, _, _)| a + 1);
        let _ = writeln!(text, "trajectory_frames {}", p.frame_count);
        let _ = writeln!(text, "frame {}", or_dash(frame));
        let _ = writeln!(text, "playing {}", p.playing);
    }
    for (dof, view, autofocus, orbit) in &cameras {
        let _ = writeln!(text, "dof {}", dof.mode.name());
        let _ = writeln!(text, "focus_distance {:.4}", dof.lens.focus_distance);
        let _ = writeln!(text, "focal_plane {}", view.show_focal_plane);
        if let Some(autofocus) = autofocus {
            let _ = writeln!(text, "autofocus {}", autofocus.enabled);
            let _ = writeln!(text, "autofocus_target {}", or_dash(autofocus.target.map(|t| format!("{t:.4}"))));
        }
        if let Some(orbit) = orbit {
            let t = orbit.target;
            let _ = writeln!(text, "camera_target {:.4},{:.4},{:.4}", t.x, t.y, t.z);
            let _ = writeln!(text, "camera_distance {:.4}", orbit.distance);
            let f = orbit.rotation * Vec3::NEG_Z;
            let _ = writeln!(text, "camera_forward {:.6},{:.6},{:.6}", f.x, f.y, f.z);
        }
    }
    if text == file.written {
        return;
    }
    // Readers never see half a file: write beside it, then rename over it.
    let partial = file.path.with_extension("partial");
    let written = std::fs::write(&partial, &text).and_then(|()| std::fs::rename(&partial, &file.path));
    match written {
        Ok(()) => file.written = text,
        Err(e) => {
            error!("cannot write the state file {}: {e}", file.path.display());
            file.written = text;
        }
    }
}
