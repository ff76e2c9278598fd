//! `molfocus bench`: load time, time to the first frame, resident memory per atom, and frame
//! times per resolution while the camera orbits; its subcommands measure one thing each, in
//! their own modules (`suite`: the headline figures as one table; `readers`: the structure
//! readers against gemmi; `occlusion`: what ambient occlusion costs; `outlines` (in
//! `toggle`, which times every mode with and without a feature): what outlines cost; `bonds`:
//! what sticks cost; `cartoon`: what the cartoon costs; `selections`: what atom selections cost; `secondary`: what DSSP costs; `surface`: what a molecular surface costs to build; `playback`: trajectory playback; `record`:
//! what movie recording adds). A benchmark prints numbers; it asserts nothing.

mod bonds;
mod cartoon;
mod data;
mod occlusion;
mod playback;
mod readers;
mod secondary;
mod selections;
mod suite;
mod surface;
mod toggle;

use super::io::load_molecule;
use super::stats::{ms, percentile};
use crate::headless::HeadlessRenderer;
use crate::optics::LookAt;
use crate::scene::Molecule;
use clap::{Args, Subcommand};
use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// `molfocus bench`: the frame benchmark, or what a subcommand measures.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: Option<BenchCommand>,
    /// Structure file (default: the embedded adenylate kinase).
    file: Option<PathBuf>,
    /// Tile this many copies of the structure (millions of atoms from a real molecule).
    #[arg(long, default_value_t = 1)]
    replicate: usize,
    #[command(flatten)]
    frames: FrameArgs,
    /// The folder of the repository's test files the benchmarks read (default: tests/data
    /// under the working folder, as when run from the repository's root).
    #[arg(long, global = true, value_name = "DIR")]
    data: Option<PathBuf>,
}

/// How many frames, at which sizes.
#[derive(Args)]
struct FrameArgs {
    /// Timed frames per resolution.
    #[arg(long, default_value_t = 60)]
    frames: usize,
    /// Resolutions, WIDTHxHEIGHT, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "640x360,1280x720,1920x1080", value_parser = parse_size)]
    sizes: Vec<(u32, u32)>,
}

impl FrameArgs {
    fn validate(&self) -> Result<(), Box<dyn Error>> {
        if self.frames == 0 || self.sizes.is_empty() {
            return Err("--frames and --sizes must be positive".into());
        }
        Ok(())
    }
}

/// What one benchmark measures.
#[derive(Subcommand)]
enum BenchCommand {
    /// The project's headline figures as one table (the standard views in every mode, lit and
    /// flat, at each of --sizes; loads; a million atoms), with the device's name: what to run
    /// on a GPU to report numbers. Run it from the repository root (it reads tests/data; or
    /// give --data).
    Suite(FrameArgs),
    /// The structure readers: read time of each file against gemmi's (when Python's gemmi is
    /// installed), and the bad files' refusal time and memory (default: the project's test
    /// files).
    Readers {
        /// The files to read.
        files: Vec<PathBuf>,
    },
    /// What ambient occlusion costs: its CPU time from 3 thousand to a million atoms, and every
    /// mode's frame with and without it in the standard views (at the first of --sizes).
    Occlusion(FrameArgs),
    /// What outlines cost: every mode's frame with and without them in the standard views (at
    /// the first of --sizes).
    Outlines(FrameArgs),
    /// What sticks cost: bond perception from 3 thousand to a million atoms, and the sharp
    /// frame of each style against spheres (at the first of --sizes).
    Bonds(FrameArgs),
    /// What the cartoon costs: its trace and its per-frame build from 214 to 3,000 residues,
    /// and its sharp frame against spheres (at the first of --sizes).
    Cartoon(FrameArgs),
    /// What atom selections cost: parse and evaluation times on a protein in water and on a
    /// water box.
    Selections,
    /// What DSSP costs, from 214 to 30,000 residues.
    Secondary,
    /// What a solvent-excluded surface costs: its build from 3 thousand to 30 thousand atoms
    /// (beside PyMOL's, where it is installed), its rebuild per trajectory frame, and its frame
    /// in each mode against the cartoon's (at the first of --sizes).
    Surface(FrameArgs),
    /// Trajectory playback: open, seek, decode and apply frames of TRAJ over FILE.
    Playback {
        /// Structure file (default: the embedded adenylate kinase).
        #[arg(long)]
        file: Option<PathBuf>,
        /// The trajectory.
        traj: PathBuf,
        /// Tile this many copies of the structure.
        #[arg(long, default_value_t = 1)]
        replicate: usize,
    },
    /// What movie recording adds to drawing (readback, encoding), at the first of --sizes.
    Record {
        /// Structure file (default: the embedded adenylate kinase).
        file: Option<PathBuf>,
        #[command(flatten)]
        frames: FrameArgs,
    },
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

/// Runs the benchmark asked for and prints its table.
pub fn run(args: BenchArgs) -> Result<(), Box<dyn Error>> {
    data::set_folder(args.data);
    match args.what {
        Some(BenchCommand::Suite(f)) => f.validate().and_then(|()| suite::run(&f.sizes, f.frames.min(15))),
        Some(BenchCommand::Readers { files }) => readers::run(files),
        Some(BenchCommand::Occlusion(f)) => f.validate().and_then(|()| occlusion::run(f.sizes[0], f.frames.min(5))),
        Some(BenchCommand::Outlines(f)) => f.validate().and_then(|()| {
            let note = "black, one pixel wide, on every primitive";
            toggle::frame_costs(f.sizes[0], f.frames.min(5), "outlines", note, &mut |renderer, on| {
                Ok(renderer.set_outline(on.then_some(crate::optics::Outline::DEFAULT))?)
            })
        }),
        Some(BenchCommand::Bonds(f)) => f.validate().and_then(|()| bonds::run(f.sizes[0], f.frames.min(15))),
        Some(BenchCommand::Cartoon(f)) => f.validate().and_then(|()| cartoon::run(f.sizes[0], f.frames.min(15))),
        Some(BenchCommand::Selections) => selections::run(),
        Some(BenchCommand::Secondary) => secondary::run(),
        Some(BenchCommand::Surface(f)) => f.validate().and_then(|()| surface::run(f.sizes[0], f.frames.min(5))),
        Some(BenchCommand::Playback { file, traj, replicate }) => {
            playback::run(load_molecule(file.as_deref())?, &traj, replicate.max(1))
        }
        Some(BenchCommand::Record { file, frames }) => {
            frames.validate()?;
            let (w, h) = frames.sizes[0];
            super::record::bench(load_molecule(file.as_deref())?, w, h, frames.frames)
        }
        None => {
            args.frames.validate()?;
            if args.replicate == 0 {
                return Err("--replicate must be positive".into());
            }
            frame_times(args.file, args.replicate, &args.frames)
        }
    }
}

/// Load, spawn, first frame, memory per atom and orbiting frame times of one structure.
fn frame_times(file: Option<PathBuf>, replicate: usize, frames: &FrameArgs) -> Result<(), Box<dyn Error>> {
    let (w0, h0) = frames.sizes[0];
    let mut renderer = HeadlessRenderer::new(w0, h0)?;
    renderer.run_frames(3);
    let empty_app = resident_bytes();

    let start = Instant::now();
    let mut molecule = load_molecule(file.as_deref())?;
    let load = start.elapsed();
    if replicate > 1 {
        molecule = Molecule { structure: Arc::new(molecule.structure.replicate(replicate)), ..molecule };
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

    println!("molfocus bench: {} x {replicate} = {atoms} atoms", molecule.name);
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
    for &(w, h) in &frames.sizes {
        renderer.resize(w, h)?;
        look = LookAt::framing(centre, radius + 2.0, 40.0, w as f32 / h as f32);
        let mut times = Vec::with_capacity(frames.frames);
        for i in 0..frames.frames + 5 {
            // Orbit one degree per frame about the vertical axis through the centre.
            let angle = i as f32 * step;
            let offset = bevy::math::Quat::from_rotation_y(angle) * (look.eye - look.target);
            renderer.set_camera(&LookAt { eye: look.target + offset, ..look })?;
            let t = renderer.timed_frame();
            if i >= 5 {
                times.push(t);
            }
        }
        let count = times.len();
        let mut pick = |q: f64| percentile(&mut times, q);
        let median = pick(0.5);
        println!(
            "{:>11} {:>7} {:>10.2} {:>8.2} {:>8.2} {:>12.1}",
            format!("{w}x{h}"),
            count,
            ms(median),
            ms(pick(0.1)),
            ms(pick(0.9)),
            median.as_secs_f64() * 1e9 / atoms as f64
        );
    }
    Ok(())
}
