//! `molfocus record` end to end: frame counts and sizes, determinism, split ranges that
//! concatenate to the whole movie, interruption, and bad input.

use super::support::{covered, data, fails_with, iou, molfocus};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("molfocus-movie-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 2-second path over adk_open.pdb with a focus pull onto residue 150.
fn path_file(dir: &Path) -> PathBuf {
    let text = format!(
        r#"(version: 1, structure: "{}", keyframes: [
            (time: 0, eye: (-3.7, 9.6, 140), target: (-3.7, 9.6, 14.3), aperture: 6),
            (time: 1, eye: (40, 9.6, 110), target: (-3.7, 9.6, 14.3), focus: Residues("150")),
            (time: 2, eye: (60, 20, 60), target: (0, 10, 10), focus: Residues("150"), easing: EaseInOut),
        ])"#,
        data("adk_open.pdb").display()
    );
    let path = dir.join("path.ron");
    std::fs::write(&path, text).unwrap();
    path
}

fn record(path: &Path, out: &str, extra: &[&str]) -> Output {
    let base = ["record", path.to_str().unwrap(), "-o", out, "--width", "96", "--height", "64", "--fps", "15"];
    let run = molfocus(&[&base[..], extra].concat());
    assert!(!String::from_utf8_lossy(&run.stderr).contains("panicked"), "{}", String::from_utf8_lossy(&run.stderr));
    run
}

fn pngs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    files.sort();
    files
}

#[test]
fn two_seconds_at_15_fps_are_30_frames_and_split_ranges_concatenate() {
    let dir = scratch("frames");
    let path = path_file(&dir);
    let whole = dir.join("whole");
    let split = dir.join("split");
    std::fs::create_dir_all(&whole).unwrap();
    std::fs::create_dir_all(&split).unwrap();
    let pattern = |d: &Path| d.join("%05d.png").to_str().unwrap().to_string();
    let run = record(&path, &pattern(&whole), &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let frames = pngs(&whole);
    assert_eq!(frames.len(), 30);
    assert_eq!((frames[0].0.as_str(), frames[29].0.as_str()), ("00000.png", "00029.png"));
    for (name, bytes) in [&frames[0], &frames[29]] {
        let image = image::load_from_memory(bytes).unwrap();
        assert_eq!((image.width(), image.height()), (96, 64), "{name}");
    }
    // A frame on a keyframe is `render` of that keyframe's camera and lens (coverage, the
    // recording's 2 x 2 antialiasing), byte for byte: the first, and the second at t = 1 s.
    let keyframe = |name: &str, look: &[&str]| {
        let png = dir.join(format!("{name}.png"));
        let (pdb, out) = (data("adk_open.pdb"), png.to_str().unwrap().to_string());
        let base = ["render", pdb.to_str().unwrap(), "-o", &out, "--width", "96", "--height", "64", "--up", "0,1,0"];
        let lens = ["--aperture", "6", "--dof", "coverage", "--supersample", "2"];
        let run = molfocus(&[&base[..], &lens, look].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read(&png).unwrap()
    };
    assert!(frames[0].1 == keyframe("key0", &["--eye=-3.7,9.6,140", "--target=-3.7,9.6,14.3"]), "frame 0");
    let key1 = keyframe("key1", &["--eye=40,9.6,110", "--target=-3.7,9.6,14.3", "--focus", "150"]);
    assert!(frames[15].1 == key1, "frame 15, at the second keyframe, focused on residue 150");
    // Two halves, as two cluster nodes would render them, give the same files.
    for range in ["0..12", "12..30"] {
        let run = record(&path, &pattern(&split), &["--frames", range]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    assert!(pngs(&split) == frames, "split renders differ from the whole movie");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_frame_renders_byte_identical() {
    let dir = scratch("determinism");
    let path = path_file(&dir);
    let out = |name: &str| dir.join(format!("{name}-%03d.png")).to_str().unwrap().to_string();
    // The reference, and lens-mask, whose lists fill in a different order every run.
    for (mode, samples) in [("reference", "16"), ("lens-mask", "64")] {
        for name in ["first", "second"] {
            let run = record(
                &path,
                &out(&format!("{mode}-{name}")),
                &["--frames", "17..18", "--dof", mode, "--samples", samples],
            );
            assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        }
        let read = |name: &str| std::fs::read(dir.join(format!("{mode}-{name}-017.png"))).unwrap();
        assert!(read("first") == read("second"), "{mode}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn ffmpeg_present() -> bool {
    Command::new("ffprobe").arg("-version").output().is_ok_and(|o| o.status.success())
}

#[test]
fn mp4_has_every_frame_and_an_interrupted_run_leaves_nothing() {
    assert!(ffmpeg_present(), "this test needs ffmpeg and ffprobe (Debian: apt-get install ffmpeg)");
    let dir = scratch("mp4");
    let path = path_file(&dir);
    let movie = dir.join("movie.mp4");
    let run = record(&path, movie.to_str().unwrap(), &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-show_entries",
            "stream=nb_read_frames,width,height,pix_fmt,codec_name",
        ])
        .args(["-of", "csv=p=0"])
        .arg(&movie)
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&probe.stdout).trim(), "h264,96,64,yuv420p,30");

    // Ctrl-C in the middle of a longer movie: no file under the output name, a message.
    let interrupted = dir.join("interrupted.mp4");
    let child = Command::new(env!("CARGO_BIN_EXE_molfocus"))
        .args(["record", path.to_str().unwrap(), "-o", interrupted.to_str().unwrap()])
        .args(["--width", "320", "--height", "240", "--fps", "60", "--dof", "reference", "--samples", "64"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let partial = dir.join("interrupted.mp4.partial");
    let start = Instant::now();
    while !partial.exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "recording never started");
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(1500));
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(stderr.contains("interrupted after") && stderr.contains("nothing was written"), "{stderr}");
    assert!(!interrupted.exists() && !partial.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_recordings_are_clear_errors_and_write_nothing() {
    let dir = scratch("bad");
    let path = path_file(&dir);
    let movie = dir.join("x.mp4");
    let fails = |args: &[&str], needle: &str| fails_with(args, &[needle]);
    let p = path.to_str().unwrap();
    let m = movie.to_str().unwrap();
    fails(&["record", p, "-o", m, "--fps", "0"], "--fps");
    fails(&["record", p, "-o", m, "--fps", "-5"], "--fps");
    fails(&["record", p, "-o", m, "--width", "0"], "image size");
    fails(&["record", p, "-o", "/no/such/folder/x.mp4"], "/no/such/folder/x.mp4");
    fails(&["record", p, "-o", dir.join("frames-%d.txt").to_str().unwrap()], "write .mp4, .mov, .gif or a PNG pattern");
    let malformed = dir.join("malformed.ron");
    std::fs::write(&malformed, "(version: 1,\n  keyframes: [\n    (time: 0, eye: (1, 2), target: (0, 0, 0)),\n  ])")
        .unwrap();
    fails(&["record", malformed.to_str().unwrap(), "-o", m], "malformed.ron: 3:");
    let unknown = dir.join("unknown.ron");
    let text = std::fs::read_to_string(&path).unwrap().replace("Residues(\"150\")", "Residues(\"A:999\")");
    std::fs::write(&unknown, text).unwrap();
    fails(&["record", unknown.to_str().unwrap(), "-o", m], "keyframe 2: focus A:999");
    assert!(!movie.exists() && !dir.join("x.mp4.partial").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_turntable_needs_no_path_file() {
    let dir = scratch("turntable");
    let pattern = dir.join("%02d.png");
    let pdb = data("adk_open.pdb");
    let run = molfocus(&[
        "record",
        pdb.to_str().unwrap(),
        "--turntable",
        "360",
        "--seconds",
        "1",
        "--fps",
        "8",
        "--focus",
        "150",
        "--width",
        "64",
        "--height",
        "48",
        "-o",
        pattern.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let frames = pngs(&dir);
    assert_eq!(frames.len(), 8);
    // Frame 0 is `render`'s opening view; frame 4, half a turn later, the same view with the eye
    // turned 180 degrees about the view's up through the target (each focused on residue 150).
    let structure = molfocus::structure::load_path(&pdb).unwrap().structure;
    let start = molfocus::cli::args::opening_view(&structure, 40.0, 64.0 / 48.0);
    let turned =
        bevy::math::Quat::from_axis_angle(start.up.normalize(), 180f32.to_radians()) * (start.eye - start.target);
    let view = |name: &str, look: &[String]| {
        let png = dir.join(format!("{name}.png"));
        let out = png.to_str().unwrap();
        let base = ["render", pdb.to_str().unwrap(), "-o", out, "--width", "64", "--height", "48", "--focus", "150"];
        let look: Vec<&str> = look.iter().map(String::as_str).collect();
        let run = molfocus(&[&base[..], &["--dof", "coverage", "--supersample", "2"], &look].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read(&png).unwrap()
    };
    assert!(frames[0].1 == view("start", &[]), "the turntable starts at the opening view");
    let v = |p: bevy::math::Vec3| format!("{},{},{}", p.x, p.y, p.z);
    let half = [
        format!("--eye={}", v(start.target + turned)),
        format!("--target={}", v(start.target)),
        format!("--up={}", v(start.up)),
    ];
    assert!(frames[4].1 == view("half", &half), "half a turn");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Records a path file's text (a 1-second movie at 15 fps) and returns its frames.
fn record_movie(name: &str, path_text: String) -> Vec<(String, Vec<u8>)> {
    let dir = scratch(name);
    let path = dir.join("movie.ron");
    std::fs::write(&path, path_text).unwrap();
    let pattern = dir.join("%02d.png");
    let run = record(&path, pattern.to_str().unwrap(), &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let frames = pngs(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    frames
}

/// Frame k of a movie that moves one trajectory frame per movie frame, against `molfocus render`
/// of that trajectory frame from the same camera: the same picture, byte for byte.
fn assert_frames_show_their_trajectory_frames(
    name: &str,
    frames: &[(String, Vec<u8>)],
    structure: &str,
    trajectory: &str,
) {
    let dir = scratch(&format!("render-{name}"));
    for k in [0, 7, 14] {
        let out = dir.join(format!("frame-{k}.png"));
        let frame = (k + 1).to_string();
        let run = molfocus(&[
            "render",
            structure,
            "--traj",
            trajectory,
            "--frame",
            &frame,
            "-o",
            out.to_str().unwrap(),
            "--eye",
            "0,0,150",
            "--target",
            "0,0,0",
            "--width",
            "96",
            "--height",
            "64",
            "--dof",
            "off",
            "--supersample",
            "2",
        ]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        assert!(std::fs::read(&out).unwrap() == frames[k].1, "movie frame {k} shows trajectory frame {frame}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_movie_plays_its_trajectory_on_the_movie_clock() {
    // 15 frames a second, trajectory frame 1 at 0 s and 16 at 1 s: movie frame k shows frame k + 1.
    let (structure, trajectory) = (data("adk_open.pdb"), data("adk_dims.dcd"));
    let frames = record_movie(
        "trajectory",
        format!(
            r#"(version: 1, structure: "{}", trajectory: "{}", keyframes: [
            (time: 0, eye: (0, 0, 150), target: (0, 0, 0), dof: Off, frame: 1, easing: Linear),
            (time: 1, eye: (0, 0, 150), target: (0, 0, 0), frame: 16),
        ])"#,
            structure.display(),
            trajectory.display()
        ),
    );
    assert_eq!(frames.len(), 15);
    assert_frames_show_their_trajectory_frames(
        "trajectory",
        &frames,
        structure.to_str().unwrap(),
        trajectory.to_str().unwrap(),
    );
}

/// A multi-model structure is its own trajectory, as in the window: a path that names no
/// trajectory but moves through frames plays the models.
#[test]
fn a_movie_over_a_multi_model_file_plays_its_models() {
    let models = data("nmr_neopetrosiamide.pdb");
    let frames = record_movie(
        "models",
        format!(
            r#"(version: 1, structure: "{}", keyframes: [
            (time: 0, eye: (0, 0, 150), target: (0, 0, 0), dof: Off, frame: 1, easing: Linear),
            (time: 1, eye: (0, 0, 150), target: (0, 0, 0), frame: 16),
        ])"#,
            models.display()
        ),
    );
    assert_eq!(frames.len(), 15);
    let models = models.to_str().unwrap();
    assert_frames_show_their_trajectory_frames("models", &frames, models, models);
}

/// The window's preview plays the draft through the same movie systems as `record`: the
/// moment it shows is the draft's at the preview's time, and stopping it hands the camera back.
#[test]
fn the_window_preview_shows_the_draft_through_the_movie_systems() {
    use bevy::prelude::*;
    use molfocus::interact::OrbitCamera;
    use molfocus::movie::play::MoviePlayPlugin;
    use molfocus::movie::preview::{MovieDraft, MoviePlugin};
    use molfocus::movie::{CameraPath, MovieMoment};
    use molfocus::optics::{DofMode, Lens, LookAt};
    use molfocus::playback::PlaybackPlugin;
    use molfocus::render::{DepthOfFieldSettings, MoleculeView};
    use molfocus::scene::{Molecule, ScenePlugin};
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, ScenePlugin, PlaybackPlugin, MoviePlayPlugin, MoviePlugin));
    app.insert_resource(Molecule::new("adk", molfocus::structure::load_path(&data("adk_open.pdb")).unwrap()));
    let start = LookAt { eye: Vec3::Z * 50.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
    let lens = Lens { focus_distance: 50.0, aperture_radius: 2.0 };
    app.world_mut().spawn((
        Transform::default(),
        Projection::default(),
        MoleculeView::default(),
        OrbitCamera::from_look_at(&start),
        DepthOfFieldSettings { mode: DofMode::Coverage, lens, samples: 256, samples_per_frame: 4 },
    ));
    let path = CameraPath::parse(
        "draft.ron",
        r#"(version: 1, keyframes: [
            (time: 0, eye: (-3.7, 9.6, 140), target: (-3.7, 9.6, 14.3), aperture: 6, dof: Reference),
            (time: 2, eye: (40, 9.6, 110), target: (-3.7, 9.6, 14.3), focus: Residues("150")),
        ])"#,
    )
    .unwrap();
    let mut draft = app.world_mut().resource_mut::<MovieDraft>();
    draft.path.keyframes = path.keyframes.clone();
    draft.preview = Some((2.0, false));
    app.update();
    let moment = app.world().get_resource::<MovieMoment>().expect("the preview shows a moment").clone();
    assert_eq!(moment.time, 2.0);
    let world = app.world_mut();
    let (transform, orbit, dof) =
        world.query::<(&Transform, &OrbitCamera, &DepthOfFieldSettings)>().single(world).unwrap();
    assert!(transform.translation.distance(Vec3::new(40.0, 9.6, 110.0)) < 1e-3, "{}", transform.translation);
    assert!(orbit.target.distance(Vec3::new(-3.7, 9.6, 14.3)) < 1e-3);
    assert_eq!((dof.mode, dof.samples, dof.samples_per_frame), (DofMode::Reference, 256, 4));
    assert!((dof.lens.aperture_radius - 6.0).abs() < 1e-4);
    app.world_mut().resource_mut::<MovieDraft>().preview = None;
    app.update();
    assert!(app.world().get_resource::<MovieMoment>().is_none(), "a stopped preview shows no movie");
}

/// A turntable of a trajectory whose frames sit elsewhere than its topology's coordinates (a
/// CHARMM DCD, and the XTC mdtraj writes of it) frames and turns about the frame it shows: its
/// first frame is `render --frame 1` (the opening view of that frame), and no frame of the
/// turn cuts the molecule at the image's edge.
#[test]
fn a_turntable_of_a_trajectory_turns_about_its_first_frame() {
    let pdb = data("adk_open.pdb");
    for (name, trajectory) in [("dcd", data("adk_dims.dcd")), ("xtc", data("writers/adk_dims_mdtraj.xtc"))] {
        let dir = scratch(&format!("turntable-traj-{name}"));
        let common = ["--width", "320", "--height", "180", "--style", "spheres", "--ao", "off", "--dof", "off"];
        let common = [&common[..], &["--supersample", "1", "--traj", trajectory.to_str().unwrap()]].concat();
        let pattern = dir.join("%02d.png");
        let turn = ["record", pdb.to_str().unwrap(), "--turntable", "60", "--seconds", "1", "--fps", "6", "-o"];
        let run = molfocus(&[&turn[..], &[pattern.to_str().unwrap()], &common].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let still = dir.join("still.png");
        let render = ["render", pdb.to_str().unwrap(), "--frame", "1", "-o", still.to_str().unwrap()];
        let run = molfocus(&[&render[..], &common].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let still = covered(&std::fs::read(&still).unwrap()).2;
        let frames: Vec<_> = pngs(&dir).into_iter().filter(|(n, _)| n != "still.png").collect();
        assert_eq!(frames.len(), 6, "{name}");
        let first = covered(&frames[0].1).2;
        let overlap = iou(&first, &still);
        assert!(overlap >= 0.98, "{name}: the turntable's first frame against render --frame 1: IoU {overlap:.3}");
        for (file, png) in &frames {
            let (w, h, mask) = covered(png);
            let edge = (0..w).any(|x| mask[x as usize] || mask[((h - 1) * w + x) as usize])
                || (0..h).any(|y| mask[(y * w) as usize] || mask[(y * w + w - 1) as usize]);
            assert!(!edge, "{name}: {file} cuts the molecule at the image's edge");
            assert!(mask.iter().filter(|&&c| c).count() > (w * h / 20) as usize, "{name}: {file} shows the molecule");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// A movie rendered as the Slurm job array of docs/record-array.sbatch renders it (its tasks one
/// after another here), then joined, is the movie `record` writes alone: the same PNG frames,
/// byte for byte, and the same MP4. A shard run again writes the same files; a missing,
/// unfinished or damaged shard is named by `join`, which then writes nothing.
#[test]
fn a_movie_in_shards_joins_into_the_movie_record_writes_alone() {
    let dir = scratch("shards");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/record-array.sbatch");
    let camera = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/adk_flythrough.ron");
    let options = "--ao off --supersample 1 --dof coverage";
    let size =
        ["--width", "160", "--height", "90", "--fps", "2", "--ao", "off", "--supersample", "1", "--dof", "coverage"];
    let alone = dir.join("alone");
    std::fs::create_dir_all(&alone).unwrap();
    for output in [alone.join("%05d.png"), dir.join("alone.mp4")] {
        let run =
            molfocus(&[&["record", camera.to_str().unwrap(), "-o", output.to_str().unwrap()][..], &size].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    let parts = dir.join("parts");
    let shard = |k: usize| {
        let run = Command::new("bash")
            .arg(&script)
            .env("MOLFOCUS", env!("CARGO_BIN_EXE_molfocus"))
            .env("CAMERA_PATH", &camera)
            .env("PARTS", &parts)
            .envs([("WIDTH", "160"), ("HEIGHT", "90"), ("FPS", "2"), ("MOLFOCUS_OPTIONS", options)])
            .envs([("SLURM_ARRAY_TASK_ID", k.to_string()), ("SLURM_ARRAY_TASK_COUNT", "4".to_string())])
            .output()
            .unwrap();
        assert!(run.status.success(), "shard {k}: {}", String::from_utf8_lossy(&run.stderr));
    };
    (1..=4).for_each(shard);
    let join = |output: &Path| molfocus(&["join", parts.to_str().unwrap(), "-o", output.to_str().unwrap()]);
    let joined = dir.join("joined.mp4");
    let run = join(&joined);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let frames = pngs(&parts);
    let expected = pngs(&alone);
    assert_eq!(expected.len(), 12);
    assert_eq!(frames.len(), expected.len());
    for ((name, bytes), (alone_name, alone_bytes)) in frames.iter().zip(&expected) {
        assert!(bytes == alone_bytes, "{name} differs from {alone_name}, the frame record wrote alone");
    }
    assert!(std::fs::read(&joined).unwrap() == std::fs::read(dir.join("alone.mp4")).unwrap(), "the joined MP4");
    // Run again, a shard writes the same files.
    let before = pngs(&parts);
    shard(2);
    assert!(pngs(&parts) == before, "shard 2 run twice");

    let refused = |what: &str, needles: &[&str]| {
        let out = dir.join(format!("{what}.mp4"));
        let run = join(&out);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{what}: {stderr}");
        for needle in needles {
            assert!(stderr.contains(needle), "{what}: expected {needle:?} in {stderr}");
        }
        assert!(!out.exists() && !dir.join(format!("{what}.mp4.partial")).exists(), "{what}: nothing is written");
    };
    let frame = parts.join("frame_0000007.png");
    let bytes = std::fs::read(&frame).unwrap();
    std::fs::write(&frame, &bytes[..bytes.len() / 2]).unwrap();
    refused("truncated", &["frame 7", "is not what shard 3 wrote", "render their shards again"]);
    std::fs::remove_file(parts.join("shard_3_of_4.json")).unwrap();
    std::fs::remove_file(parts.join("shard_1_of_4.json")).unwrap();
    refused("missing", &["shard(s) 1, 3 of 4 missing or unfinished"]);
    fails_with(
        &[&["record", camera.to_str().unwrap(), "--shard", "2/4", "-o", "movie.mp4"][..], &size].concat(),
        &["-o names the folder", "molfocus join"],
    );
    let run = molfocus(&[&["record", camera.to_str().unwrap(), "--shard", "5/4", "-o", "p"][..], &size].concat());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("expected K/N with 1 <= K <= N"), "{stderr}");
    fails_with(
        &[&["record", camera.to_str().unwrap(), "--shard", "13/13", "-o", "p"][..], &size].concat(),
        &["12 frames, fewer than 13 shards"],
    );
    fails_with(&["join", dir.join("alone").to_str().unwrap(), "-o", "x.mp4"], &["no shard manifest"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--background transparent`: PNG frames and QuickTime ProRes 4444 keep the alpha (the frame
/// ffmpeg decodes from the .mov is the PNG frame, alpha and all, to ProRes's rounding); MP4
/// says it cannot and composites over black.
#[test]
fn a_transparent_movie_keeps_its_alpha_in_png_frames_and_prores_4444() {
    assert!(ffmpeg_present(), "this test needs ffmpeg and ffprobe (Debian: apt-get install ffmpeg)");
    let dir = scratch("transparent");
    let path = path_file(&dir);
    let transparent = ["--background", "transparent"];
    let frames = dir.join("%02d.png");
    assert!(record(&path, frames.to_str().unwrap(), &transparent).status.success());
    let png = image::open(dir.join("01.png")).unwrap().to_rgba8();
    let alpha: Vec<u8> = png.pixels().map(|p| p[3]).collect();
    assert!(alpha.contains(&0) && alpha.contains(&255), "background transparent, molecule opaque");
    let movie = dir.join("movie.mov");
    let run = record(&path, movie.to_str().unwrap(), &transparent);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-show_entries", "stream=codec_name,profile,pix_fmt", "-of", "csv=p=0"])
        .arg(&movie)
        .output()
        .unwrap();
    let probed = String::from_utf8_lossy(&probe.stdout).trim().to_string();
    assert!(probed.starts_with("prores,4444,yuva444p"), "{probed}");
    let decoded = dir.join("decoded.png");
    let out = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(&movie)
        .args(["-vf", r"select=eq(n\,1)", "-frames:v", "1", "-pix_fmt", "rgba", "-y"])
        .arg(&decoded)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let decoded = image::open(&decoded).unwrap().to_rgba8();
    let worst_alpha = decoded.pixels().zip(png.pixels()).map(|(a, b)| a[3].abs_diff(b[3])).max().unwrap();
    assert!(worst_alpha <= 2, "the .mov's alpha is the frame's, {worst_alpha} levels off at worst");
    let mp4 = dir.join("movie.mp4");
    let run = record(&path, mp4.to_str().unwrap(), &transparent);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success() && stderr.contains("holds no alpha") && stderr.contains(".mov"), "{stderr}");
}
