//! `molfocus bench FILE --traj TRAJ [--replicate N]`: what trajectory playback costs. Opening
//! (the frame index) and seeking; decoding a frame (the decoder thread's work); `--pbc whole`
//! and `center:protein` on a decoded frame (the decoder thread's work too, where the frames
//! state a box); the frame's ambient occlusion (the occlusion worker's work, as the window does
//! it for every frame it shows); applying it to the atoms (the main thread's work, one
//! `App::update` of the playback systems). With
//! `--replicate N`, the trajectory is replicated as the structure is (written once to a
//! temporary XTC file), for millions of moving atoms.

use crate::cli::stats::{ms, percentile};
use crate::occlusion::OcclusionSettings;
use crate::pbc::{PbcMode, Periodic};
use crate::playback::{OpenTrajectoriesPlugin, Playback, PlaybackPlugin};
use crate::scene::{Molecule, ScenePlugin};
use crate::selection::words::is_protein;
use crate::trajectory::{self, FrameSource};
use bevy::prelude::*;
use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

fn stats(mut times: Vec<Duration>) -> (f64, f64, f64) {
    let mut pick = |q: f64| ms(percentile(&mut times, q));
    (pick(0.5), pick(0.9), pick(1.0))
}

/// Writes `copies` tiled copies of every frame as an XTC file, nm, GROMACS precision.
fn write_replicated(source: &Path, molecule: &Molecule, copies: usize, out: &Path) -> Result<(), Box<dyn Error>> {
    let atoms = molecule.structure.atoms.len();
    let mut opened = trajectory::open(source, atoms)?;
    let offsets = molecule.structure.replica_offsets(copies);
    let mut writer = molly::XTCWriter::create(out)?;
    let mut frame = Vec::new();
    for index in 0..opened.source.frame_count() {
        let info = opened.source.read_frame(index, &mut frame)?;
        let positions = offsets
            .iter()
            .flat_map(|o| frame.iter().map(move |p| (*p + *o) / 10.0))
            .flat_map(|p| p.to_array())
            .collect();
        let boxvec = Default::default();
        let step = info.step.unwrap_or(index as u64) as u32;
        let time = info.time_ps.unwrap_or(index as f32);
        writer.write_frame(&molly::Frame { step, time, boxvec, precision: 1000.0, positions })?;
    }
    Ok(())
}

pub fn run(molecule: Molecule, trajectory_path: &Path, copies: usize) -> Result<(), Box<dyn Error>> {
    let mut path: PathBuf = trajectory_path.to_path_buf();
    let replicated = std::env::temp_dir().join(format!("molfocus-bench-{}-x{copies}.xtc", std::process::id()));
    if copies > 1 {
        let start = Instant::now();
        write_replicated(trajectory_path, &molecule, copies, &replicated)?;
        println!(
            "wrote the trajectory x {copies} to {} in {:.1} s",
            replicated.display(),
            start.elapsed().as_secs_f64()
        );
        path = replicated.clone();
    }
    let molecule = if copies > 1 {
        Molecule { structure: Arc::new(molecule.structure.replicate(copies)), ..molecule }
    } else {
        molecule
    };
    let atoms = molecule.structure.atoms.len();
    let result = measure(molecule, &path, atoms);
    if copies > 1 {
        let _ = std::fs::remove_file(&replicated);
    }
    result
}

/// What `--pbc` adds to each frame: each mode applied to every frame of `source`, in the box the
/// frame states, and the work done once per structure before. None where there is no box.
fn pbc_costs(
    molecule: &Molecule,
    source: &mut dyn FrameSource,
) -> Result<Vec<(PbcMode, Duration, Vec<Duration>)>, Box<dyn Error>> {
    let structure = &molecule.structure;
    let mut modes = vec![PbcMode::Whole];
    if structure.residues.iter().any(|r| is_protein(structure, r)) {
        modes.push("center:protein".parse()?);
    }
    let mut rows = Vec::new();
    let mut frame = Vec::new();
    for mode in modes {
        let start = Instant::now();
        let Some(periodic) = Periodic::new(structure, &mode)? else { continue };
        let prepare = start.elapsed();
        let mut times = Vec::new();
        for index in 0..source.frame_count() {
            let info = source.read_frame(index, &mut frame)?;
            if periodic.cell_for(info.cell.as_ref()).is_none() {
                return Ok(Vec::new());
            }
            let start = Instant::now();
            periodic.apply(&mut frame, info.cell.as_ref())?;
            times.push(start.elapsed());
        }
        rows.push((mode, prepare, times));
    }
    Ok(rows)
}

/// The default ambient occlusion of every frame of `source`, as the window's worker works it out.
fn occlusion_costs(molecule: &Molecule, source: &mut dyn FrameSource) -> Result<Vec<Duration>, Box<dyn Error>> {
    let settings = OcclusionSettings { enabled: true, ..OcclusionSettings::default() };
    let radii: Vec<f32> = molecule.structure.atoms.iter().map(|a| a.element.vdw_radius_angstrom()).collect();
    let mut frame = Vec::new();
    (0..source.frame_count())
        .map(|index| {
            source.read_frame(index, &mut frame)?;
            let spheres: Vec<_> = frame.iter().zip(&radii).map(|(p, r)| p.extend(*r)).collect();
            let start = Instant::now();
            std::hint::black_box(settings.packed(&spheres));
            Ok(start.elapsed())
        })
        .collect()
}

fn measure(molecule: Molecule, path: &Path, atoms: usize) -> Result<(), Box<dyn Error>> {
    // Opening and seeking, as scrubbing does: open, then read frames in a scattered order.
    let start = Instant::now();
    let mut opened = trajectory::open(path, atoms)?;
    let open_time = start.elapsed();
    let n = opened.source.frame_count();
    let mut out = Vec::new();
    let scattered: Vec<usize> = (0..n.min(20)).map(|i| (i * 7919 + 13) % n).collect();
    let seeks: Vec<Duration> = scattered
        .iter()
        .map(|&i| {
            let t = Instant::now();
            opened.source.read_frame(i, &mut out).map(|_| t.elapsed())
        })
        .collect::<Result<_, _>>()?;
    let first_seek = {
        let mut fresh = trajectory::open(path, atoms)?;
        let t = Instant::now();
        fresh.source.read_frame(n - 1, &mut out)?;
        t.elapsed()
    };
    let decode: Vec<Duration> = (0..n)
        .map(|i| {
            let t = Instant::now();
            opened.source.read_frame(i, &mut out).map(|_| t.elapsed())
        })
        .collect::<Result<_, _>>()?;
    let pbc = pbc_costs(&molecule, opened.source.as_mut())?;
    let occlusion = occlusion_costs(&molecule, opened.source.as_mut())?;

    // The main thread: the playback systems in an app with the molecule's entities.
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, ScenePlugin, PlaybackPlugin, OpenTrajectoriesPlugin));
    app.insert_resource(molecule);
    app.update();
    app.world_mut().write_message(crate::playback::OpenTrajectory(path.to_path_buf()));
    let mut apply = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(600);
    for frame in 0..n {
        // Every update is timed; the one that puts the frame on the atoms is the apply.
        loop {
            if let Some(mut playback) = app.world_mut().get_resource_mut::<Playback>() {
                playback.head.position = frame as f64;
            }
            let t = Instant::now();
            app.update();
            let elapsed = t.elapsed();
            if app.world().get_resource::<Playback>().and_then(|p| p.shown).map(|s| s.0) == Some(frame) {
                apply.push(elapsed);
                break;
            }
            if Instant::now() > deadline {
                return Err(format!("frame {} was never shown", frame + 1).into());
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    println!("molfocus bench --traj: {} ({n} frames of {atoms} atoms)", path.display());
    println!("open + frame index: {:.1} ms", ms(open_time));
    println!("open + first read of the last frame: {:.1} ms", ms(open_time + first_seek));
    let (seek_median, _, seek_max) = stats(seeks);
    println!("seek + read a scattered frame: median {seek_median:.2} ms, max {seek_max:.2} ms");
    println!();
    println!("{:<40} {:>10} {:>8} {:>8}", "per frame", "median ms", "p90 ms", "max ms");
    let (d50, d90, dmax) = stats(decode);
    println!("{:<40} {d50:>10.2} {d90:>8.2} {dmax:>8.2}", "decode (decoder thread)");
    for (mode, _, times) in &pbc {
        let (p50, p90, pmax) = stats(times.clone());
        println!("{:<40} {p50:>10.2} {p90:>8.2} {pmax:>8.2}", format!("--pbc {mode} (decoder thread)"));
    }
    let (o50, o90, omax) = stats(occlusion);
    println!("{:<40} {o50:>10.2} {o90:>8.2} {omax:>8.2}", "ambient occlusion (worker thread)");
    let (a50, a90, amax) = stats(apply);
    println!("{:<40} {a50:>10.2} {a90:>8.2} {amax:>8.2}", "apply (main thread, one app update)");
    println!();
    for (mode, prepare, _) in &pbc {
        println!("--pbc {mode}: bonds under the box and molecules, once per structure: {:.1} ms", ms(*prepare));
    }
    println!(
        "sustained playback (CPU side, decoder and main thread in parallel): {:.0} frames/s, {:.0} with occlusion (its worker in parallel too)",
        1000.0 / d50.max(a50),
        1000.0 / d50.max(a50).max(o50)
    );
    Ok(())
}
