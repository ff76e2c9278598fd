//! Trajectory readers on real files, against values read independently (a separate Python
//! `struct` parse of adk_dims.dcd; the GRO file of the same system for the XTC), random access
//! against sequential reading, the stream's decoder thread, and bad files.

use super::support::data;
use bevy::math::Vec3;
use molfocus::structure::load_path;
use molfocus::trajectory::{FrameStream, Trajectory, TrajectoryError, open};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn frames_of(trajectory: &mut Trajectory, order: impl Iterator<Item = usize>) -> Vec<(usize, Vec<Vec3>)> {
    order
        .map(|i| {
            let mut out = Vec::new();
            trajectory.source.read_frame(i, &mut out).unwrap();
            (i, out)
        })
        .collect()
}

fn assert_close(a: Vec3, b: Vec3, tolerance: f32) {
    assert!(a.distance(b) <= tolerance, "{a} vs {b}");
}

#[test]
fn adk_dims_dcd_has_98_frames_of_3341_atoms_and_known_coordinates() {
    let mut t = open(&data("adk_dims.dcd"), 3341).unwrap();
    assert_eq!((t.source.frame_count(), t.source.atom_count()), (98, 3341));
    assert!(t.warnings.iter().any(|w| w.contains("claims 500 frames")), "{:?}", t.warnings);
    // First and last atom of frames 1, 51 and 98, from a Python struct parse of the file.
    let known = [
        (0, Vec3::new(11.736044, 8.500797, -10.445281), Vec3::new(5.585402, 17.589624, -6.965662)),
        (50, Vec3::new(14.518455, 6.73684, -7.597803), Vec3::new(9.684959, 15.386415, -5.850358)),
        (97, Vec3::new(15.876622, 6.848703, -8.291452), Vec3::new(12.376507, 14.945225, -6.560634)),
    ];
    let mut out = Vec::new();
    for (frame, first, last) in known {
        let info = t.source.read_frame(frame, &mut out).unwrap();
        assert_close(out[0], first, 1e-5);
        assert_close(out[3340], last, 1e-5);
        // ISTART 1000, NSAVC 1000, DELTA 0.0204548 AKMA = 1 fs: frame k is at (k + 1) ps.
        assert!((info.time_ps.unwrap() - (frame as f32 + 1.0)).abs() < 1e-3, "{info:?}");
    }
}

#[test]
fn random_access_equals_sequential_reading() {
    for (file, atoms) in [("adk_dims.dcd", 3341), ("adk_oplsaa.xtc", 47681), ("nmr_neopetrosiamide.pdb", 392)] {
        let mut t = open(&data(file), atoms).unwrap();
        let n = t.source.frame_count();
        let sequential = frames_of(&mut t, 0..n);
        // A permutation of every frame: a stride prime to the count, from an offset.
        let gcd = |mut a: usize, mut b: usize| {
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        };
        let stride = (7..).find(|&s| gcd(s, n) == 1).unwrap();
        let shuffled: Vec<usize> = (0..n).map(|i| (i * stride + 3) % n).collect();
        let mut visited = shuffled.clone();
        visited.sort();
        assert_eq!(visited, (0..n).collect::<Vec<_>>(), "{file}: every frame once");
        for (i, frame) in frames_of(&mut t, shuffled.into_iter()) {
            assert_eq!(frame, sequential[i].1, "{file} frame {i}");
        }
        assert_ne!(sequential[0].1, sequential[n - 1].1, "{file}: the atoms move");
    }
}

#[test]
fn xtc_files_decode_in_angstrom_with_their_times() {
    let tiny = open(&data("xtc_test_only_10_frame_10_atoms.xtc"), 10).unwrap();
    assert_eq!((tiny.source.frame_count(), tiny.source.atom_count()), (10, 10));
    let mut t = open(&data("adk_oplsaa.xtc"), 47681).unwrap();
    assert_eq!(t.source.frame_count(), 10);
    let mut out = Vec::new();
    let times: Vec<f32> = (0..10).map(|i| t.source.read_frame(i, &mut out).unwrap().time_ps.unwrap()).collect();
    assert!(times.windows(2).all(|w| (w[1] - w[0] - 100.0).abs() < 1e-3), "{times:?}");
    // The GRO file is the same system at the first frame, written at 0.001 nm precision.
    let gro = load_path(&data("adk_oplsaa.gro")).unwrap().structure;
    t.source.read_frame(0, &mut out).unwrap();
    let worst = gro.atoms.iter().zip(&out).map(|(a, p)| a.position.distance(*p)).fold(0.0f32, f32::max);
    assert!(worst < 0.02, "XTC frame 1 is {worst} Å from the GRO coordinates");
}

#[test]
fn multi_model_pdb_and_multi_frame_gro_play_as_trajectories() {
    let path = data("nmr_neopetrosiamide.pdb");
    let structure = load_path(&path).unwrap().structure;
    let mut t = open(&path, structure.atoms.len()).unwrap();
    assert_eq!((t.source.frame_count(), t.source.atom_count()), (24, 392));
    let mut out = Vec::new();
    t.source.read_frame(0, &mut out).unwrap();
    // Model 1 is the structure: the frame reader keeps the structure's atom order.
    for (atom, p) in structure.atoms.iter().zip(&out) {
        assert_close(atom.position, *p, 1e-4);
    }
    let mut gro = open(&data("two_water_gro_multiframe.gro"), 6).unwrap();
    assert_eq!(gro.source.frame_count(), 2, "the file holds two frames of two waters");
    gro.source.read_frame(1, &mut out).unwrap();
    assert_close(out[0], Vec3::new(12.30, 16.28, 11.13), 1e-4);
}

#[test]
fn the_stream_decodes_off_thread_what_direct_reading_gives() {
    let mut direct = open(&data("adk_dims.dcd"), 3341).unwrap();
    let mut stream = FrameStream::new(open(&data("adk_dims.dcd"), 3341).unwrap());
    assert_eq!(stream.frame_count, 98);
    for index in [42, 43, 0, 97] {
        let mut expected = Vec::new();
        direct.source.read_frame(index, &mut expected).unwrap();
        let got = stream.wait_for(index, Duration::from_secs(10)).unwrap();
        assert_eq!((got.index, &got.positions), (index, &expected));
    }
    // Prefetch: ask for a window, and it arrives without waiting on each frame.
    stream.want(&[10, 11, 12, 13]);
    let start = std::time::Instant::now();
    while (10..14).any(|i| stream.get(i).is_none()) {
        assert!(stream.receive().is_empty());
        assert!(start.elapsed() < Duration::from_secs(10), "prefetch did not arrive");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(stream.get(42).is_none(), "frames outside the window are let go");
    assert!(stream.wait_for(500, Duration::from_secs(5)).is_err());
}

fn temp_copy(name: &str, tag: &str, edit: impl FnOnce(&mut Vec<u8>)) -> PathBuf {
    let mut bytes = std::fs::read(data(name)).unwrap();
    edit(&mut bytes);
    let path = std::env::temp_dir().join(format!("molfocus-{}-{tag}-{name}", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    path
}

fn error_of(path: &Path, atoms: usize) -> String {
    let Err(error): Result<_, TrajectoryError> = open(path, atoms) else { panic!("an error") };
    let text = error.to_string();
    assert!(text.contains(&path.display().to_string()), "{text}");
    text
}

#[test]
fn bad_trajectories_are_clear_errors_naming_file_and_frame() {
    assert!(error_of(&data("bad/empty.dcd"), 3341).contains("empty"));
    let not_dcd = temp_copy("adk_open.pdb", "renamed", |_| {});
    let not_dcd_path = not_dcd.with_extension("dcd");
    std::fs::rename(&not_dcd, &not_dcd_path).unwrap();
    assert!(error_of(&not_dcd_path, 3341).contains("not a DCD file"));
    let mismatch = error_of(&data("adk_oplsaa.xtc"), 3341);
    assert!(mismatch.contains("47681") && mismatch.contains("3341"), "{mismatch}");

    // A truncated XTC: the whole frames before the cut still play.
    let cut = temp_copy("adk_oplsaa.xtc", "cut", |b| b.truncate(b.len() - 1000));
    let t = open(&cut, 47681).unwrap();
    assert_eq!(t.source.frame_count(), 9);
    assert!(t.warnings.iter().any(|w| w.contains("frame 10")), "{:?}", t.warnings);

    // Corrupted compressed data in frame 4: that frame is an error naming it, never a panic,
    // and the other frames still decode.
    let frame_bytes = 1_651_716 / 10;
    let corrupt = temp_copy("adk_oplsaa.xtc", "corrupt", |b| {
        for byte in &mut b[3 * frame_bytes + 5000..3 * frame_bytes + 5400] {
            *byte = !*byte;
        }
    });
    let mut t = open(&corrupt, 47681).unwrap();
    let mut out = Vec::new();
    let results: Vec<Result<_, _>> = (0..t.source.frame_count()).map(|i| t.source.read_frame(i, &mut out)).collect();
    let bad: Vec<String> = results.iter().filter_map(|r| r.as_ref().err()).map(|e| e.to_string()).collect();
    assert!(!bad.is_empty() && bad.iter().all(|e| e.contains("frame 4")), "{bad:?}");
    assert!(results[0].is_ok() && results[9].is_ok());
    // From the command line: a message naming file and frame, no panic on the terminal.
    let out = std::env::temp_dir().join(format!("molfocus-corrupt-{}.png", std::process::id()));
    let pdb = data("adk_oplsaa.pdb");
    super::support::fails_with(
        &[
            "render",
            pdb.to_str().unwrap(),
            "--traj",
            corrupt.to_str().unwrap(),
            "--frame",
            "4",
            "-o",
            out.to_str().unwrap(),
        ],
        &["adk_oplsaa.xtc: frame 4:", "corrupted"],
    );
    assert!(!out.exists());
    for path in [not_dcd_path, cut, corrupt] {
        std::fs::remove_file(path).unwrap();
    }
}

/// The playback systems on a real trajectory, without a window: frames land in the atoms'
/// positions in place (the same entities), interpolation blends two frames.
#[test]
fn playback_writes_frames_into_the_same_atom_entities() {
    use bevy::prelude::*;
    use molfocus::playback::{OpenTrajectoriesPlugin, OpenTrajectory, Playback, PlaybackPlugin};
    use molfocus::scene::{AtomIndex, AtomPosition, Molecule, ScenePlugin};
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, ScenePlugin, PlaybackPlugin, OpenTrajectoriesPlugin));
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    app.insert_resource(Molecule::new("adk", loaded));
    app.update();
    app.world_mut().write_message(OpenTrajectory(data("adk_dims.dcd")));
    let positions = |app: &mut App| {
        let mut q = app.world_mut().query::<(Entity, &AtomIndex, &AtomPosition)>();
        let mut v: Vec<(Entity, u32, Vec3)> = q.iter(app.world()).map(|(e, i, p)| (e, i.0, p.0)).collect();
        v.sort_by_key(|x| x.1);
        v
    };
    let before = positions(&mut app);
    let shown = |app: &mut App, wanted: (usize, usize, f32)| {
        let start = std::time::Instant::now();
        while app.world().get_resource::<Playback>().and_then(|p| p.shown) != Some(wanted) {
            assert!(start.elapsed() < Duration::from_secs(20), "frame {wanted:?} never shown");
            app.update();
            std::thread::sleep(Duration::from_millis(2));
        }
    };
    shown(&mut app, (0, 0, 0.0));
    let mut direct = open(&data("adk_dims.dcd"), 3341).unwrap();
    let (mut f0, mut f1) = (Vec::new(), Vec::new());
    direct.source.read_frame(0, &mut f0).unwrap();
    direct.source.read_frame(1, &mut f1).unwrap();
    let first = positions(&mut app);
    assert_eq!(first.iter().map(|x| x.0).collect::<Vec<_>>(), before.iter().map(|x| x.0).collect::<Vec<_>>());
    assert!(first.iter().zip(&f0).all(|(a, p)| a.2 == *p));
    {
        let mut playback = app.world_mut().resource_mut::<Playback>();
        playback.interpolate = true;
        playback.head.position = 0.25;
    }
    shown(&mut app, (0, 1, 0.25));
    for (atom, (p, q)) in positions(&mut app).iter().zip(f0.iter().zip(&f1)) {
        assert!(atom.2.distance(p.lerp(*q, 0.25)) < 1e-4);
    }
}

/// During playback autofocus follows the selected residue as it moves: the focus target is the
/// view depth of its centroid in the frame on screen, and the lens follows through the pull.
#[test]
fn autofocus_follows_a_moving_residue() {
    use bevy::prelude::*;
    use molfocus::focus::{Autofocus, FocusPlugin, SelectedAtoms};
    use molfocus::optics::Lens;
    use molfocus::playback::{OpenTrajectoriesPlugin, OpenTrajectory, Playback, PlaybackPlugin};
    use molfocus::render::{DepthOfFieldSettings, DofMode};
    use molfocus::scene::{Molecule, ScenePlugin};
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, ScenePlugin, PlaybackPlugin, OpenTrajectoriesPlugin, FocusPlugin));
    let structure = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let residue = 150u32;
    app.insert_resource(SelectedAtoms::only(&structure.structure, residue));
    app.insert_resource(Molecule::new("adk", structure));
    let eye = Vec3::new(0.0, 0.0, 150.0);
    let lens = Lens { focus_distance: 150.0, aperture_radius: 5.0 };
    app.world_mut().spawn((
        GlobalTransform::from(Transform::from_translation(eye).looking_at(Vec3::ZERO, Vec3::Y)),
        DepthOfFieldSettings { mode: DofMode::Coverage, lens, samples: 1, samples_per_frame: 1 },
        Autofocus { pull_duration: 0.0, ..default() },
    ));
    app.update();
    app.world_mut().write_message(OpenTrajectory(data("adk_dims.dcd")));
    let mut direct = open(&data("adk_dims.dcd"), 3341).unwrap();
    let range = {
        let molecule = app.world().resource::<Molecule>();
        molecule.structure.residues[residue as usize].atoms.clone()
    };
    let mut targets = Vec::new();
    for frame in [0usize, 97] {
        let start = std::time::Instant::now();
        loop {
            if let Some(mut playback) = app.world_mut().get_resource_mut::<Playback>() {
                playback.head.position = frame as f64;
            }
            app.update();
            let shown = app.world().get_resource::<Playback>().and_then(|p| p.shown);
            if shown == Some((frame, frame, 0.0)) {
                // One more update: autofocus ran on the new positions.
                app.update();
                break;
            }
            assert!(start.elapsed() < Duration::from_secs(20));
            std::thread::sleep(Duration::from_millis(2));
        }
        let mut positions = Vec::new();
        direct.source.read_frame(frame, &mut positions).unwrap();
        let atoms = &positions[range.start as usize..range.end as usize];
        let centroid = atoms.iter().copied().sum::<Vec3>() / atoms.len() as f32;
        let analytic = eye.z - centroid.z;
        let mut q = app.world_mut().query::<(&Autofocus, &DepthOfFieldSettings)>();
        let (autofocus, dof) = q.single(app.world()).unwrap();
        let target = autofocus.target.unwrap();
        assert!((target - analytic).abs() < 1e-3, "frame {frame}: target {target}, centroid depth {analytic}");
        assert!((dof.lens.focus_distance - target).abs() < 1e-3, "a zero-length pull lands at once");
        targets.push(target);
    }
    assert!((targets[0] - targets[1]).abs() > 0.5, "the residue moves in depth: {targets:?}");
}

/// One code path for "where are the camera, the focus and the trajectory at time t": the movie
/// systems put the play head on the path's frame, and the camera and the focus on the shot
/// whose residue centroid is taken from that frame's atoms, for a recording's camera (all lens
/// samples each frame) and for the window's (an orbit camera and autofocus, its own samples).
#[test]
fn a_movie_moment_places_play_head_camera_and_focus_from_the_frame_it_shows() {
    use bevy::prelude::*;
    use molfocus::focus::Autofocus;
    use molfocus::interact::OrbitCamera;
    use molfocus::movie::play::MoviePlayPlugin;
    use molfocus::movie::{CameraPath, MovieMoment, MovieSamples, Script};
    use molfocus::optics::{DofMode, Lens, LookAt};
    use molfocus::playback::{Playback, PlaybackPlugin};
    use molfocus::render::{DepthOfFieldSettings, MoleculeView};
    use molfocus::scene::{Molecule, ScenePlugin};
    let structure = load_path(&data("adk_open.pdb")).unwrap().structure;
    let path = CameraPath::parse(
        "test.ron",
        r#"(version: 1, keyframes: [
            (time: 0, eye: (-3.7, 9.6, 140), target: (-3.7, 9.6, 14.3), aperture: 6, frame: 1, focus: Residues("150")),
            (time: 2, eye: (60, 20, 60), target: (0, 10, 10), frame: 98, focus: Residues("150"), dof: Reference),
        ])"#,
    )
    .unwrap();
    let focus = path.focus_atoms(&structure).unwrap();
    let script = Script::Path { path, focus };
    let residue = structure.residues[149].atoms.clone();
    let mut direct = open(&data("adk_dims.dcd"), 3341).unwrap();
    // The recording's mode is overridden (as `record --dof` does); the window's is the path's.
    let cases =
        [(MovieSamples::EachFrame(Some(16)), Some(DofMode::LensMask), false), (MovieSamples::Camera, None, true)];
    for (samples, mode, window) in cases {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, ScenePlugin, PlaybackPlugin, MoviePlayPlugin));
        app.insert_resource(Molecule::new("adk", load_path(&data("adk_open.pdb")).unwrap()));
        app.update();
        app.insert_resource(Playback::new(FrameStream::new(open(&data("adk_dims.dcd"), 3341).unwrap())));
        let start = LookAt { eye: Vec3::Z * 50.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
        let camera = app.world_mut().spawn((Transform::default(), Projection::default(), MoleculeView::default())).id();
        if window {
            let lens = Lens { focus_distance: 50.0, aperture_radius: 2.0 };
            app.world_mut().entity_mut(camera).insert((
                OrbitCamera::from_look_at(&start),
                Autofocus::default(),
                DepthOfFieldSettings { mode: DofMode::Coverage, lens, samples: 256, samples_per_frame: 4 },
            ));
        }
        let time = 1.3;
        app.insert_resource(MovieMoment { script: script.clone(), time, mode, samples });
        for _ in 0..200 {
            app.update();
            let mut playback = app.world_mut().resource_mut::<Playback>();
            if playback.shows_head() {
                break;
            }
            playback.wait_for_head(Duration::from_secs(20)).unwrap();
        }
        // Shown: frame 1 + 97 * 1.3 / 2 = 64.05, blended between frames 64 and 65 (from 1).
        let playback = app.world().resource::<Playback>();
        assert_eq!(playback.shown.map(|(a, b, _)| (a, b)), Some((63, 64)));
        let blend = playback.shown.unwrap().2;
        let (mut a, mut b) = (Vec::new(), Vec::new());
        direct.source.read_frame(63, &mut a).unwrap();
        direct.source.read_frame(64, &mut b).unwrap();
        let atoms: Vec<Vec3> = residue.clone().map(|i| a[i as usize].lerp(b[i as usize], blend)).collect();
        let centroid = atoms.iter().copied().sum::<Vec3>() / atoms.len() as f32;
        let shot = script.shot(time, |_| Some(centroid));
        let world = app.world_mut();
        let (transform, dof) = world.query::<(&Transform, &DepthOfFieldSettings)>().single(world).unwrap();
        assert!(transform.translation.distance(shot.look.eye) < 1e-4);
        let focus = dof.lens.focus_distance;
        assert!((focus - shot.lens.focus_distance).abs() < 1e-3, "{focus} vs {}", shot.lens.focus_distance);
        assert_eq!(dof.mode, mode.unwrap_or(DofMode::Coverage));
        let expected = if window { (256, 4) } else { (16, 16) };
        assert_eq!((dof.samples, dof.samples_per_frame), expected, "window: {window}");
        if window {
            let (orbit, autofocus) = world.query::<(&OrbitCamera, &Autofocus)>().single(world).unwrap();
            assert!(orbit.target.distance(shot.look.target) < 1e-4);
            assert!(!autofocus.enabled, "the movie's focus keys drive the focus");
        }
    }
}
