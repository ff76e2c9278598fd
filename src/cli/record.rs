//! `molfocus record`: a camera path (or a turntable) rendered offline, frame-exact (frame k is
//! at time k / fps, whatever the machine's speed), at any size, to MP4 (H.264, yuv420p) or GIF
//! through the `ffmpeg` binary over a pipe, or to numbered PNG frames. A movie is written to a
//! temporary name and renamed when complete; an interrupted or failed run removes it and says
//! how far it got. `--frames A..B` renders part of a movie, for splitting one across machines.

use super::args::{StyleArgs, check_samples};
use super::io::load_molecule;
use crate::headless::{Background, HeadlessRenderer};
use crate::movie::record::{Progress, Sink};
use crate::movie::shard::{self, Movie, Shard};
use crate::movie::{CameraPath, MovieMoment, MovieSamples, Script, Turntable};
use crate::optics::{DEFAULT_F_NUMBER, DEFAULT_FOV_Y_DEGREES, Lens, LookAt};
use crate::render::DofMode;
use crate::scene::Molecule;
use crate::selection::Selection;
use crate::trajectory::Trajectory;
use clap::Args;
use glam::Vec3;
use std::error::Error;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// `molfocus record`: a movie from a camera path or a turntable.
#[derive(Args)]
pub struct RecordArgs {
    /// Camera path file (RON, see docs/camera-path.md); with --turntable, the structure file.
    input: PathBuf,
    /// Output: a .mp4 or .gif file, or a PNG pattern such as frames/%05d.png (global frame
    /// numbers, from 0).
    #[arg(short, long, value_name = "OUT")]
    output: String,
    /// Structure file (default: the one the path file names).
    #[arg(long, value_name = "FILE")]
    structure: Option<PathBuf>,
    /// Trajectory (default: the one the path file names, or the structure file's own models
    /// when it has several). A turntable shows its first frame.
    #[arg(long, value_name = "TRAJ")]
    traj: Option<PathBuf>,
    #[arg(long, default_value_t = 1280)]
    width: u32,
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Frames per second of the movie.
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    fps: f32,
    /// Render only frames A..B (from 0, B excluded) of the movie.
    #[arg(long, value_name = "A..B", conflicts_with = "shard")]
    frames: Option<String>,
    /// Render the K-th of N equal parts of the movie (K from 1; a Slurm array task's
    /// `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`) into the folder -o names, as PNG frames
    /// and a manifest; `molfocus join FOLDER -o movie.mp4` checks the parts and makes the movie.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Depth-of-field mode for every frame, overriding the path's.
    #[arg(long, value_enum)]
    dof: Option<DofMode>,
    /// Lens samples of the reference and lens-mask modes (default 256 and 64).
    #[arg(long, allow_hyphen_values = true)]
    samples: Option<i64>,
    /// Turntable: turn this many degrees about the vertical axis (no path file).
    #[arg(long, value_name = "DEGREES", allow_hyphen_values = true)]
    turntable: Option<f32>,
    /// Length of a turntable, s.
    #[arg(long, default_value_t = 8.0, allow_hyphen_values = true)]
    seconds: f32,
    /// Turntable focus: a selection (default: the molecule's centre).
    #[arg(long, value_name = "SELECTION")]
    focus: Option<String>,
    /// Turntable lens: f-number, 35 mm equivalent (default f/2; or --aperture).
    #[arg(long, value_name = "N", conflicts_with = "aperture")]
    f_number: Option<f32>,
    /// Turntable lens radius, Å.
    #[arg(long, value_name = "ANGSTROM")]
    aperture: Option<f32>,
    /// Antialiasing: N x N samples per pixel, filtered in linear light (1: none), so that
    /// edges do not crawl as the camera moves. The reference mode takes them from its lens
    /// samples at no extra cost.
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=crate::pixels::supersample::MAX_SUPERSAMPLE as i64))]
    supersample: u32,
    #[command(flatten)]
    style: StyleArgs,
}

/// How a recording is watched and stopped from outside: frames done of how many, and a flag
/// that stops it before the next frame (the command line's Ctrl-C; a script's KeyboardInterrupt).
#[derive(Debug, Default)]
pub struct Watch {
    /// Set to stop before the next frame.
    pub cancel: AtomicBool,
    /// Frames recorded.
    pub done: AtomicUsize,
    /// Frames to record (0 until the movie is loaded).
    pub total: AtomicUsize,
    /// Whether progress goes only to these counts (a script shows its own), not to stderr.
    pub quiet: bool,
}

/// The command line's recording, which Ctrl-C stops.
static COMMAND_LINE: Watch =
    Watch { cancel: AtomicBool::new(false), done: AtomicUsize::new(0), total: AtomicUsize::new(0), quiet: false };

fn parse_range(text: &str, total: usize) -> Result<std::ops::Range<usize>, String> {
    let bad = || format!("--frames {text:?}: expected A..B with 0 <= A < B <= {total} (the movie has {total} frames)");
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = if b.trim().is_empty() { total } else { b.trim().parse().map_err(|_| bad())? };
    if a >= b || b > total {
        return Err(bad());
    }
    Ok(a..b)
}

/// The movie, the molecule it shows (`handed`, or the structure file's) and the trajectory it
/// plays: the one named, or the structure file's own models when the path moves through frames
/// (as the window plays them).
fn load_script(
    args: &RecordArgs,
    handed: Option<Molecule>,
) -> Result<(Script, Molecule, Option<Trajectory>), Box<dyn Error>> {
    if args.focus.is_some() && args.turntable.is_none() {
        return Err("--focus is for --turntable; a path file focuses per keyframe (focus: Residues(\"A:42\"))".into());
    }
    let (script_path, structure_file, trajectory_file) = match args.turntable {
        Some(_) => (None, Some(args.structure.clone().unwrap_or(args.input.clone())), args.traj.clone()),
        None => {
            let path = CameraPath::load(&args.input)?;
            let named = |p: &Option<PathBuf>| p.as_ref().map(|f| CameraPath::resolve(&args.input, f));
            let structure = args.structure.clone().or_else(|| named(&path.structure));
            let trajectory = args.traj.clone().or_else(|| named(&path.trajectory));
            (Some(path), structure, trajectory)
        }
    };
    // A path written in the viewer over its embedded molecule names no structure.
    let molecule = match handed {
        Some(molecule) => molecule,
        None => load_molecule(structure_file.as_deref())?,
    };
    let molecule = molecule.with_pbc(&args.style.pbc)?.with_secondary(args.style.ss);
    super::io::report_pbc_note(&molecule);
    let own_models = (molecule.structure.model_count > 1
        && script_path.as_ref().is_some_and(CameraPath::plays_trajectory))
    .then(|| molecule.path.clone())
    .flatten();
    let mut trajectory = trajectory_file.or(own_models).map(|t| molecule.open_trajectory(&t)).transpose()?;
    // A turntable shows the trajectory's first frame: its framing, pivot, orientation and
    // default focus come from the atoms there, as `render --frame 1` frames them, not from the
    // topology's coordinates (which an MD engine may have centred anywhere).
    let molecule = match (&mut trajectory, args.turntable) {
        (Some(trajectory), Some(_)) => {
            let mut positions = Vec::new();
            trajectory.source.read_frame(0, &mut positions)?;
            molecule.with_positions(&positions)
        }
        _ => molecule,
    };
    let structure = &molecule.structure;
    let script = match (script_path, args.turntable) {
        (Some(path), _) => {
            let focus = path.focus_atoms(structure).map_err(|e| format!("{}: {e}", args.input.display()))?;
            Script::Path { path, focus }
        }
        (None, Some(degrees)) => {
            if !(args.seconds.is_finite() && args.seconds > 0.0 && degrees.is_finite()) {
                return Err(format!(
                    "--turntable {degrees} --seconds {}: need finite degrees and positive seconds",
                    args.seconds
                )
                .into());
            }
            let aspect = args.width as f32 / args.height.max(1) as f32;
            let start = super::args::opening_view(structure, DEFAULT_FOV_Y_DEGREES, aspect);
            let aperture_radius = match (args.aperture, args.f_number) {
                (Some(a), _) if a.is_finite() && a >= 0.0 => a,
                (None, Some(n)) if n.is_finite() && n > 0.0 => {
                    Lens::from_f_number(1.0, n, start.fov_y_degrees).aperture_radius
                }
                (None, None) => Lens::from_f_number(1.0, DEFAULT_F_NUMBER, start.fov_y_degrees).aperture_radius,
                _ => return Err("--aperture must be 0 or more, --f-number positive".into()),
            };
            let focus = args
                .focus
                .as_ref()
                .map(|text| {
                    let selection: Selection = text.parse().map_err(|e| format!("--focus: {e}"))?;
                    let atoms = selection.atoms(structure).map_err(|e| format!("--focus: {e}"))?;
                    Ok::<_, Box<dyn Error>>(atoms.indices().collect::<Vec<u32>>())
                })
                .transpose()?;
            let turn = Turntable { start, degrees, seconds: args.seconds, aperture_radius, mode: DofMode::Coverage };
            Script::Turntable { turn, focus }
        }
        (None, None) => unreachable!("a path file unless --turntable"),
    };
    Ok((script, molecule, trajectory))
}

/// The lens samples of the reference and lens-mask (`None`: each mode's default), checked
/// against every mode the movie shows, and each frame's camera: both before the first frame.
fn check_movie(
    args: &RecordArgs,
    script: &Script,
    frames: &std::ops::Range<usize>,
) -> Result<Option<u32>, Box<dyn Error>> {
    let modes = args.dof.map_or_else(|| script.modes(), |mode| vec![mode]);
    for mode in modes {
        check_samples(args.samples, mode)?;
    }
    for k in frames.clone() {
        let t = k as f32 / args.fps;
        script.shot(t, |_| None).look.validate().map_err(|e| format!("frame {k} (t = {t} s): {e}"))?;
    }
    Ok(args.samples.map(|n| n as u32))
}

/// Records the movie, frame by frame, into its sink.
pub fn run(args: RecordArgs) -> Result<(), Box<dyn Error>> {
    let _ = ctrlc::set_handler(|| COMMAND_LINE.cancel.store(true, Ordering::SeqCst));
    run_with(args, None, &COMMAND_LINE)
}

/// The movie's frames, all shards together, as `record` with these arguments would record them.
pub fn frame_count(args: &RecordArgs, molecule: Option<Molecule>) -> Result<usize, Box<dyn Error>> {
    let (script, _, _) = load_script(args, molecule)?;
    Ok((script.duration() * args.fps).round() as usize)
}

/// Where a recording's frames go: the output named, or for a shard the folder named.
fn open_sink(args: &RecordArgs) -> Result<Sink, Box<dyn Error>> {
    let Some(shard) = args.shard else { return Sink::open(&args.output, args.width, args.height, args.fps) };
    let folder = Path::new(&args.output);
    let lower = args.output.to_ascii_lowercase();
    if [".mp4", ".mov", ".gif", ".png"].iter().any(|e| lower.ends_with(e)) {
        return Err(format!(
            "--shard {}/{}: -o names the folder its frames go to (parts/), not {}: `molfocus join parts/ -o movie.mp4` makes the movie",
            shard.index, shard.count, args.output
        )
        .into());
    }
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: cannot make the folder: {e}", folder.display()))?;
    // Not finished until its manifest is written anew.
    shard::forget_manifest(folder, shard)?;
    Sink::open(&shard::frame_pattern(folder), args.width, args.height, args.fps)
}

/// A CRC-32 of what a movie shows: its camera path file's text and every option but where the
/// frames go and which shard this is. Files are named by their file names, not their folders, so
/// that a shard rendered again from another folder is still the same movie's.
fn settings(args: &RecordArgs) -> u32 {
    let mut hasher = crc32fast::Hasher::new();
    if args.turntable.is_none() {
        hasher.update(&std::fs::read(&args.input).unwrap_or_default());
    }
    let name = |p: &Option<PathBuf>| p.as_ref().and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned());
    let described = format!(
        "{:?} {:?} {:?} {} {} {} {:?} {:?} {:?} {:?} {} {:?} {:?} {:?} {} {:?}",
        args.input.file_name(),
        name(&args.structure),
        name(&args.traj),
        args.width,
        args.height,
        args.fps,
        args.frames,
        args.dof,
        args.samples,
        args.turntable,
        args.seconds,
        args.focus,
        args.f_number,
        args.aperture,
        args.supersample,
        args.style
    );
    hasher.update(described.as_bytes());
    hasher.finalize()
}

/// Records the movie of `molecule` where one is handed over (the Python package's scenes),
/// else of the structure file the arguments name; `watch` counts the frames and can stop it.
pub fn run_with(args: RecordArgs, molecule: Option<Molecule>, watch: &Watch) -> Result<(), Box<dyn Error>> {
    watch.cancel.store(false, Ordering::SeqCst);
    watch.done.store(0, Ordering::SeqCst);
    crate::headless::check_size(args.width, args.height)?;
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1000.0) {
        return Err(format!("--fps {} must be a positive number of frames per second (at most 1000)", args.fps).into());
    }
    args.style.validate()?;
    let (script, molecule, trajectory) = load_script(&args, molecule)?;
    let total = (script.duration() * args.fps).round() as usize;
    if total == 0 {
        return Err("the movie is shorter than one frame".into());
    }
    let range = match (&args.frames, args.shard) {
        (Some(text), _) => parse_range(text, total)?,
        (None, Some(shard)) => shard.frames(total)?,
        (None, None) => 0..total,
    };
    watch.total.store(range.len(), Ordering::SeqCst);
    let samples = check_movie(&args, &script, &range)?;
    let mut renderer = HeadlessRenderer::new(args.width, args.height)?;
    renderer.set_supersample(args.supersample)?;
    args.style.apply(&mut renderer, &molecule.structure)?;
    if let Script::Path { path: CameraPath { ambient_occlusion: Some(occlusion), .. }, .. } = &script {
        renderer.set_ambient_occlusion(*occlusion);
    }
    renderer.set_molecule(molecule);
    if let Some(trajectory) = trajectory {
        renderer.set_trajectory(trajectory);
    }
    renderer.play_movie(MovieMoment { script, time: 0.0, mode: args.dof, samples: MovieSamples::EachFrame(samples) });
    let mut sink = open_sink(&args)?;
    if args.style.background() == Background::Transparent && !sink.keeps_alpha() {
        eprintln!(
            "molfocus: warning: {} holds no alpha: its frames are composited over black (write .mov, ProRes 4444, or PNG frames to keep the transparent background)",
            args.output
        );
    }
    let now = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let mut progress = Progress { total: range.len(), done: 0, start: now, terminal, last_line: now };
    let (mut render_time, mut encode_time) = (Duration::ZERO, Duration::ZERO);
    let outcome = (|| -> Result<(), Box<dyn Error>> {
        for k in range.clone() {
            if watch.cancel.load(Ordering::SeqCst) {
                return Err("interrupted".into());
            }
            renderer.set_movie_time(k as f32 / args.fps);
            let started = Instant::now();
            let capture = renderer.render().map_err(|e| format!("frame {k}: {e}"))?;
            render_time += started.elapsed();
            let started = Instant::now();
            sink.write(k, &capture.into_image())?;
            encode_time += started.elapsed();
            watch.done.fetch_add(1, Ordering::SeqCst);
            match watch.quiet {
                true => progress.done += 1,
                false => progress.tick(),
            }
        }
        Ok(())
    })();
    let done = progress.done;
    match outcome {
        Ok(()) => {
            sink.finish()?;
            if let Some(shard) = args.shard {
                let movie =
                    Movie { total, width: args.width, height: args.height, fps: args.fps, settings: settings(&args) };
                shard::write_manifest(Path::new(&args.output), shard, range.clone(), movie)?;
            }
        }
        Err(error) => {
            sink.abandon();
            if progress.terminal && !watch.quiet {
                eprintln!();
            }
            let kept = match (args.shard, args.output.to_ascii_lowercase().ends_with(".png")) {
                (Some(shard), _) => format!(
                    "the shard is unfinished (no {}): render it again",
                    Path::new(&args.output).join(shard.manifest_name()).display()
                ),
                (None, true) => format!("the {done} PNG frames written are complete"),
                (None, false) => format!("nothing was written to {}", args.output),
            };
            return Err(format!(
                "{error} after {done} of {} frames (frames {}..{}); {kept}",
                range.len(),
                range.start,
                range.end
            )
            .into());
        }
    }
    if watch.quiet {
        // A script's own bar said it all.
        return Ok(());
    }
    let per = |d: Duration| d.as_secs_f64() * 1000.0 / done.max(1) as f64;
    println!(
        "recorded {done} frames ({}x{}, {} fps) to {}: {:.1} ms/frame rendering and readback, {:.1} ms/frame encoding ({:.0}%), {:.2} frames/s",
        args.width,
        args.height,
        args.fps,
        args.output,
        per(render_time),
        per(encode_time),
        100.0 * encode_time.as_secs_f64() / (render_time + encode_time).as_secs_f64().max(1e-9),
        done as f64 / progress.start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `molfocus bench --record`: what recording adds to drawing. The same coverage-DoF turntable
/// frames drawn three ways, side by side in one run: drawn only (waiting for the GPU, nothing
/// read back), drawn and read back, and read back and encoded to H.264 by ffmpeg.
pub fn bench(molecule: crate::scene::Molecule, width: u32, height: u32, frames: usize) -> Result<(), Box<dyn Error>> {
    let structure = molecule.structure.clone();
    let (centre, radius) = structure.bounding_sphere().unwrap_or((Vec3::ZERO, 10.0));
    let start = LookAt::framing(centre, radius + 2.0, DEFAULT_FOV_Y_DEGREES, width as f32 / height as f32);
    let turn = Turntable {
        start,
        degrees: 360.0,
        seconds: frames as f32,
        aperture_radius: Lens::from_f_number(1.0, DEFAULT_F_NUMBER, start.fov_y_degrees).aperture_radius,
        mode: DofMode::Coverage,
    };
    let mut renderer = HeadlessRenderer::new(width, height)?;
    renderer.set_molecule(molecule);
    let script = Script::Turntable { turn, focus: None };
    renderer.play_movie(MovieMoment { script, time: 0.0, mode: None, samples: MovieSamples::EachFrame(None) });
    let movie = std::env::temp_dir().join(format!("molfocus-bench-{}.mp4", std::process::id()));
    let mut sink = Sink::open(movie.to_str().unwrap_or("bench.mp4"), width, height, 30.0)?;
    renderer.render()?;
    let (mut draw, mut readback, mut encode) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..frames {
        renderer.set_movie_time(k as f32);
        renderer.set_benchmark_mode(true);
        draw.push(renderer.timed_frame());
        renderer.set_benchmark_mode(false);
        let t = Instant::now();
        let capture = renderer.render()?;
        readback.push(t.elapsed());
        let t = Instant::now();
        sink.write(k, &capture.into_image())?;
        encode.push(t.elapsed());
    }
    let t = Instant::now();
    sink.finish()?;
    let flush = t.elapsed();
    let _ = std::fs::remove_file(&movie);
    let median = |mut v: Vec<Duration>| {
        v.sort();
        v[v.len() / 2].as_secs_f64() * 1000.0
    };
    let (d, r, e) = (median(draw), median(readback), median(encode) + flush.as_secs_f64() * 1000.0 / frames as f64);
    println!(
        "molfocus bench --record: {} atoms, {width}x{height}, coverage DoF turntable, {frames} frames",
        structure.atoms.len()
    );
    println!("{:<44} {:>10}", "per frame (median)", "ms");
    println!("{:<44} {d:>10.1}", "draw (waiting for the GPU, no readback)");
    println!("{:<44} {r:>10.1}", "draw + readback");
    println!("{:<44} {e:>10.1}", "encode (pipe to ffmpeg, H.264)");
    println!(
        "recording: {:.2} frames/s; readback + encoding = {:.0}% of the frame time",
        1000.0 / (r + e),
        100.0 * ((r - d).max(0.0) + e) / (r + e)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges() {
        assert_eq!(parse_range("10..20", 30).unwrap(), 10..20);
        assert_eq!(parse_range("10..", 30).unwrap(), 10..30);
        for bad in ["20..10", "0..31", "x..3", "5"] {
            assert!(parse_range(bad, 30).is_err(), "{bad}");
        }
    }
}
