//! What the commands read and write: structure files and trajectory frames in, PNGs, depth
//! images and the lens-mask report out.

use crate::app::DEFAULT_MOLECULE;
use crate::render::LensMaskStats;
pub use crate::render::capture::{save_npy, save_png};
use crate::scene::Molecule;
use crate::structure;
use std::error::Error;
use std::path::Path;

/// The molecule with its atoms where frame `frame` (1-based) of the trajectory puts them (as its
/// `--pbc` shows them).
pub fn at_trajectory_frame(molecule: Molecule, trajectory: &Path, frame: i64) -> Result<Molecule, Box<dyn Error>> {
    let mut opened = molecule.open_trajectory(trajectory)?;
    for warning in &opened.warnings {
        eprintln!("molfocus: warning: {warning}");
    }
    let count = opened.source.frame_count();
    if !(1..=count as i64).contains(&frame) {
        return Err(format!("--frame {frame}: {} has frames 1 to {count}", trajectory.display()).into());
    }
    let mut positions = Vec::new();
    opened.source.read_frame(frame as usize - 1, &mut positions)?;
    Ok(molecule.with_positions(&positions))
}

/// The molecule at frame `frame` (1-based) of `trajectory`, or as it is where no frame is asked
/// for; a frame without a trajectory (a molecule handed over has no file of its own) is an error.
pub fn at_optional_frame(
    molecule: Molecule,
    trajectory: Option<&Path>,
    frame: Option<i64>,
) -> Result<Molecule, Box<dyn Error>> {
    match (frame, trajectory) {
        (Some(frame), Some(trajectory)) => at_trajectory_frame(molecule, trajectory, frame),
        (Some(_), None) => Err("--frame needs --traj (a molecule handed over has no file of its own)".into()),
        (None, _) => Ok(molecule),
    }
}

/// Prints what the periodic box has to say about `molecule` (once per molecule: a script's next
/// image of it says nothing again).
pub fn report_pbc_note(molecule: &Molecule) {
    if let Some(note) = molecule.take_pbc_note() {
        eprintln!("molfocus: warning: {note}");
    }
}

/// Loads a structure file for a headless command, printing what the readers tolerated.
pub fn load_molecule(path: Option<&Path>) -> Result<Molecule, Box<dyn Error>> {
    let (name, loaded) = match path {
        Some(path) => (file_name(path), structure::load_path(path)?),
        None => (DEFAULT_MOLECULE.0.to_string(), structure::load_bytes(DEFAULT_MOLECULE.0, DEFAULT_MOLECULE.1)?),
    };
    for warning in &loaded.warnings {
        eprintln!("molfocus: warning: {warning}");
    }
    let molecule = Molecule::new(name, loaded);
    Ok(match path {
        Some(path) => molecule.with_path(path),
        None => molecule,
    })
}

fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// What a lens-mask frame counted, on stderr; a warning when pixels degraded.
pub fn report_lens_mask(stats: &LensMaskStats) {
    let counts = format!(
        "{} fragments, at most {} in a pixel; {} pixels degraded, {} fragments lost to a full pool",
        stats.fragments, stats.longest_list, stats.degraded_pixels, stats.lost_fragments
    );
    if stats.degraded_pixels > 0 || stats.lost_fragments > 0 {
        eprintln!("molfocus: warning: lens-mask: {counts} (raise --lens-mask-budget)");
    } else {
        eprintln!("molfocus: lens-mask: {counts}");
    }
}
