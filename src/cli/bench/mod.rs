//! `molfocus bench`: load time, time to the first frame, resident memory per atom, and frame
//! times per resolution while the camera orbits (`--traj`: trajectory playback instead, in
//! `playback`; `--readers`: the structure readers against gemmi, in `readers`; `--suite`:
//! the headline figures as one table, in `suite`; `--occlusion`: what ambient occlusion
//! costs, in `occlusion`; `--bonds`: what sticks cost, in `bonds`). A benchmark prints
//! numbers; it asserts nothing.

mod bonds;
mod occlusion;
mod playback;
mod readers;
mod suite;

use super::io::load_molecule;
use crate::headless::HeadlessRenderer;
use crate::optics::LookAt;
use crate::scene::Molecule;
use clap::Args;
use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `molfocus bench`: what to measure.
#[derive(Args)]
pub struct BenchArgs {
    /// Structure file (default: the embedded adenylate kinase).
    file: Option<PathBuf>,
    /// Tile this many copies of the structure (millions of atoms from a real molecule).
    #[arg(long, default_value_t = 1)]
    replicate: usize,
    /// Timed frames per resolution.
    #[arg(long, default_value_t = 60)]
    frames: usize,
    /// Measure what movie recording adds to drawing (readback, encoding) at the first size.
    #[arg(long, conflicts_with = "traj")]
    record: bool,
    /// Measure trajectory playback (open, seek, decode, apply) instead of rendering.
    #[arg(long, value_name = "TRAJ")]
    traj: Option<PathBuf>,
    /// Measure the structure readers instead of rendering: read time of each file against
    /// gemmi's (when Python's gemmi is installed), and the bad files' refusal time and memory.
    /// FILE and these files are read (default: the project's test files).
    #[arg(long, num_args = 0.., value_name = "FILES", conflicts_with_all = ["traj", "record"])]
    readers: Option<Vec<PathBuf>>,
    /// The project's headline figures as one table (the standard views in every mode, lit
    /// and flat, at the first of --sizes unless more are given; loads; a million atoms), with
    /// the device's name: what to run on a GPU to report numbers.
    #[arg(long, conflicts_with_all = ["traj", "record", "readers"])]
    suite: bool,
    /// What ambient occlusion costs: its CPU time from 3 thousand to a million atoms, and every
    /// mode's frame with and without it in the standard views (at the first of --sizes).
    #[arg(long, conflicts_with_all = ["traj", "record", "readers", "suite"])]
    occlusion: bool,
    /// What sticks cost: bond perception from 3 thousand to a million atoms, and the sharp
    /// frame of each style against spheres (at the first of --sizes).
    #[arg(long, conflicts_with_all = ["traj", "record", "readers", "suite", "occlusion"])]
    bonds: bool,
    /// Resolutions, WIDTHxHEIGHT, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "640x360,1280x720,1920x1080", value_parser = parse_size)]
    sizes: Vec<(u32, u32)>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let parse = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("{v:?} is not a pixel count"));
    Ok((parse(w)?, parse(h)?))
}

/// Resident set size of this process in bytes (Linux), if known.
fn resident_bytes() -> Option<u64> {
    status_bytes("VmRSS:")
}

/// A size field of /proc/self/status in bytes (`VmRSS:`, `VmHWM:`), if known.
fn status_bytes(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb =
        status.lines().find_map(|l| l.strip_prefix(field))?.trim().trim_end_matches("kB").trim().parse::<u64>().ok()?;
    Some(kb * 1024)
}

fn median(times: impl Iterator<Item = Duration>) -> Duration {
    let mut times: Vec<Duration> = times.collect();
    times.sort();
    times[times.len() / 2]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

/// Runs the benchmark asked for and prints its table.
pub fn run(args: BenchArgs) -> Result<(), Box<dyn Error>> {
    if args.replicate == 0 || args.frames == 0 || args.sizes.is_empty() {
        return Err("--replicate, --frames and --sizes must be positive".into());
    }
    if args.suite {
        return suite::run(&args.sizes, args.frames.min(15));
    }
    if args.occlusion {
        return occlusion::run(args.sizes[0], args.frames.min(5));
    }
    if args.bonds {
        return bonds::run(args.sizes[0], args.frames.min(15));
    }
    if let Some(files) = args.readers {
        return readers::run(args.file.into_iter().chain(files).collect());
    }
    if let Some(traj) = &args.traj {
        return playback::run(load_molecule(args.file.as_deref())?, traj, args.replicate);
    }
    let (w0, h0) = args.sizes[0];
    if args.record {
        return super::record::bench(load_molecule(args.file.as_deref())?, w0, h0, args.frames);
    }
    let mut renderer = HeadlessRenderer::new(w0, h0)?;
    renderer.run_frames(3);
    let empty_app = resident_bytes();

    let start = Instant::now();
    let mut molecule = load_molecule(args.file.as_deref())?;
    let load = start.elapsed();
    if args.replicate > 1 {
        molecule = Molecule { structure: Arc::new(molecule.structure.replicate(args.replicate)), ..molecule };
    }
    let atoms = molecule.structure.atoms.len();
    let (centre, radius) = molecule.structure.bounding_sphere().unwrap_or_default();
    let mut look = LookAt::framing(centre, radius + 2.0, 40.0, w0 as f32 / h0 as f32);
    renderer.set_camera(&look)?;
    let loaded = resident_bytes();
    let start = Instant::now();
    renderer.set_molecule(molecule.clone());
    renderer.update_main_world();
    let spawn = start.elapsed();
    let spawned = resident_bytes();
    // The first frame looks away from the molecule: it uploads the atoms but draws none, so
    // that the upload and the driver's per-frame geometry memory are told apart.
    renderer.set_camera(&LookAt { target: look.eye + (look.eye - look.target), ..look })?;
    let start = Instant::now();
    renderer.render()?;
    let first_frame = start.elapsed();
    let uploaded = resident_bytes();
    renderer.set_camera(&look)?;
    renderer.render()?;
    let with_molecule = resident_bytes();

    println!("molfocus bench: {} x {} = {atoms} atoms", molecule.name, args.replicate);
    println!("load (parse {}): {:.1} ms", molecule.name, ms(load));
    println!("spawn (entities, colours, radii): {:.1} ms", ms(spawn));
    println!("load + spawn: {:.1} ms", ms(load + spawn));
    println!("first frame (extract, upload, render, read back): {:.1} ms", ms(first_frame));
    if let (Some(empty), Some(loaded), Some(spawned), Some(uploaded), Some(drawn)) =
        (empty_app, loaded, spawned, uploaded, with_molecule)
    {
        let per_atom = |from: u64, to: u64| to.saturating_sub(from) as f64 / atoms as f64;
        println!(
            "resident memory: empty app {:.1} MiB, with molecule {:.1} MiB: {:.0} bytes/atom \
             (structure {:.0}, entities {:.0}, GPU buffers {:.0}, drawing {:.0})",
            empty as f64 / 1048576.0,
            drawn as f64 / 1048576.0,
            per_atom(empty, drawn),
            per_atom(empty, loaded),
            per_atom(loaded, spawned),
            per_atom(spawned, uploaded),
            per_atom(uploaded, drawn),
        );
    }
    println!();
    println!(
        "{:>11} {:>7} {:>10} {:>8} {:>8} {:>12}",
        "resolution", "frames", "median ms", "p10 ms", "p90 ms", "ns/atom"
    );
    renderer.set_benchmark_mode(true);
    let step = std::f32::consts::TAU / 360.0;
    for &(w, h) in &args.sizes {
        renderer.resize(w, h)?;
        look = LookAt::framing(centre, radius + 2.0, 40.0, w as f32 / h as f32);
        let mut times = Vec::with_capacity(args.frames);
        for i in 0..args.frames + 5 {
            // Orbit one degree per frame about the vertical axis through the centre.
            let angle = i as f32 * step;
            let offset = bevy::math::Quat::from_rotation_y(angle) * (look.eye - look.target);
            renderer.set_camera(&LookAt { eye: look.target + offset, ..look })?;
            let t = renderer.timed_frame();
            if i >= 5 {
                times.push(t);
            }
        }
        times.sort();
        let pick = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
        let median = pick(0.5);
        println!(
            "{:>11} {:>7} {:>10.2} {:>8.2} {:>8.2} {:>12.1}",
            format!("{w}x{h}"),
            times.len(),
            ms(median),
            ms(pick(0.1)),
            ms(pick(0.9)),
            median.as_secs_f64() * 1e9 / atoms as f64
        );
    }
    Ok(())
}
