//! End to end: the real app in a real X window (Xvfb), driven by synthesized pointer and key
//! events through the window system (xdotool), watched through its `--state-file`. Needs the
//! `xvfb` and `xdotool` packages (.ci/run installs them).

use molfocus::app::DEFAULT_MOLECULE;
use molfocus::structure::{Structure, load_bytes};
use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Kills what it holds when the test ends, passed or not.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn tool(name: &str) -> Command {
    let found = Command::new("sh").arg("-c").arg(format!("command -v {name}")).output();
    assert!(
        found.is_ok_and(|o| o.status.success()),
        "the window test needs `{name}` (Debian: apt-get install xvfb xdotool)"
    );
    Command::new(name)
}

/// A fresh X server on a display it picks itself; returns it and the display name.
fn start_xvfb() -> (Killed, String) {
    let mut xvfb = tool("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1280x720x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("Xvfb starts");
    let mut line = String::new();
    BufReader::new(xvfb.stdout.take().unwrap()).read_line(&mut line).expect("Xvfb names its display");
    let display = format!(":{}", line.trim());
    assert!(line.trim().parse::<u32>().is_ok(), "Xvfb wrote {line:?}");
    (Killed(xvfb), display)
}

fn read_state(path: &Path) -> HashMap<String, String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines().filter_map(|l| l.split_once(' ')).map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

/// Polls the state file until `done` holds, or fails naming what was awaited.
fn wait_for(
    path: &Path,
    what: &str,
    timeout_s: u64,
    done: impl Fn(&HashMap<String, String>) -> bool,
) -> HashMap<String, String> {
    let start = Instant::now();
    loop {
        let state = read_state(path);
        if done(&state) {
            return state;
        }
        assert!(start.elapsed() < Duration::from_secs(timeout_s), "timed out waiting for {what}; state: {state:?}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn number(state: &HashMap<String, String>, key: &str) -> f32 {
    state.get(key).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{key} in {state:?}"))
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let out = tool("xdotool").args(args).env("DISPLAY", display).output().expect("xdotool runs");
    assert!(out.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The view depth of a point at height `z` from the first view of a molecule, which looks
/// down -z from +z (LookAt::framing).
/// The view depth of `point` from the camera's home pose, as the state reports the pose (the
/// viewer opens in the molecule's oriented view, not from +z).
fn depth_from_home(point: bevy::math::Vec3, state: &HashMap<String, String>) -> f32 {
    let vector = |key: &str| {
        let v: Vec<f32> = state[key].split(',').map(|v| v.parse().unwrap()).collect();
        bevy::math::Vec3::from_slice(&v)
    };
    vector("camera_forward").dot(point - vector("camera_target")) + number(state, "camera_distance")
}

fn centroid_depth_from_home(structure: &Structure, residue: usize, state: &HashMap<String, String>) -> f32 {
    let atoms = &structure.atoms
        [structure.residues[residue].atoms.start as usize..structure.residues[residue].atoms.end as usize];
    depth_from_home(atoms.iter().map(|a| a.position).sum::<bevy::math::Vec3>() / atoms.len() as f32, state)
}

/// The real app on its own X server, ready for input.
struct Viewer {
    display: String,
    window: String,
    state_path: PathBuf,
    dir: PathBuf,
    // Dropped app first, then its X server.
    _app: Killed,
    _xvfb: Killed,
}

impl Viewer {
    fn start(name: &str, args: &[&str]) -> (Viewer, HashMap<String, String>) {
        let (xvfb, display) = start_xvfb();
        let dir = std::env::temp_dir().join(format!("molfocus-window-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let state_path: PathBuf = dir.join("state.txt");
        let mut app = Command::new(env!("CARGO_BIN_EXE_molfocus"));
        app.args(args)
            .arg("--state-file")
            .arg(&state_path)
            .env("DISPLAY", &display)
            .env("XDG_RUNTIME_DIR", &dir)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        let app = Killed(app.spawn().expect("molfocus starts"));
        let first = wait_for(&state_path, "the window to draw the molecule", 240, |s| {
            s.get("ready").is_some_and(|v| v == "true")
        });
        let window = xdotool(&display, &["search", "--sync", "--name", "^molfocus"]);
        let window = window.lines().next().expect("the molfocus window").to_string();
        (Viewer { display, window, state_path, dir, _app: app, _xvfb: xvfb }, first)
    }

    fn xdotool(&self, args: &[&str]) -> String {
        xdotool(&self.display, args)
    }

    /// Keys reach the window once it has the keyboard focus (no window manager gives it).
    fn keys(&self, keys: &[&str]) {
        self.xdotool(&["windowfocus", "--sync", &self.window]);
        self.xdotool(&[&["key"][..], keys].concat());
    }

    fn wait_for(&self, what: &str, done: impl Fn(&HashMap<String, String>) -> bool) -> HashMap<String, String> {
        wait_for(&self.state_path, what, 60, done)
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[test]
fn clicks_and_keys_in_the_real_window_select_and_refocus() {
    // A modest aperture: framing two residues brings the camera close, where a wide lens
    // blurs the far atoms over the whole window and lavapipe takes seconds a frame.
    let (viewer, first) = Viewer::start("select", &["--aperture", "2"]);
    let (display, window, state_path) = (viewer.display.clone(), viewer.window.clone(), viewer.state_path.clone());
    let structure = load_bytes(DEFAULT_MOLECULE.0, DEFAULT_MOLECULE.1).unwrap().structure;

    // The viewer opens with coverage depth of field, autofocus holding the molecule's centre
    // (its bounding box's) while nothing is selected.
    assert_eq!((first["residues"].as_str(), first["dof"].as_str()), ("-", "coverage"));
    let (low, high) = structure.bounds().unwrap();
    let centre = depth_from_home((low + high) * 0.5, &first);
    let first = wait_for(&state_path, "autofocus on the molecule's centre", 30, |s| {
        s.get("autofocus_target").and_then(|t| t.parse::<f32>().ok()).is_some_and(|t| (t - centre).abs() < 0.05)
            && (number(s, "focus_distance") - centre).abs() < 0.05
    });

    // Hover: find a pixel over the molecule (right of the panel), as the app reports it.
    let candidates = [(700, 360), (640, 300), (760, 420), (700, 250), (620, 480), (800, 330)];
    let (x, y, atom) = candidates
        .iter()
        .find_map(|&(x, y)| {
            // From the empty corner first, so that what the state says is about this pixel.
            xdotool(&display, &["mousemove", "--window", &window, "1250", "700"]);
            wait_for(&state_path, "the pointer to leave the molecule", 30, |s| {
                s.get("hovered").is_some_and(|h| h == "-")
            });
            xdotool(&display, &["mousemove", "--window", &window, &x.to_string(), &y.to_string()]);
            let start = Instant::now();
            while start.elapsed() < Duration::from_secs(5) {
                let state = read_state(&state_path);
                if let Some(atom) = state.get("hovered").and_then(|a| a.parse::<usize>().ok()) {
                    return Some((x, y, atom));
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            None
        })
        .expect("the pointer finds an atom over the molecule");
    let residue = structure.atoms[atom].residue as usize;

    // Click: the atom's residue is selected and the focal plane glides to its centroid.
    xdotool(&display, &["click", "1"]);
    let expected = residue.to_string();
    let clicked = wait_for(&state_path, "the click to select a residue", 30, |s| s.get("residues") == Some(&expected));
    let analytic = centroid_depth_from_home(&structure, residue, &clicked);
    let target = number(&clicked, "autofocus_target");
    assert!((target - analytic).abs() < 0.05, "autofocus aims at {target}, the centroid is at depth {analytic}");
    assert!((target - number(&first, "focus_distance")).abs() > 0.05, "the test needs a focus change to see");
    wait_for(&state_path, "the focus pull to arrive", 30, |s| {
        s.get("focus_distance").and_then(|f| f.parse::<f32>().ok()).is_some_and(|f| (f - target).abs() < 0.02)
    });

    // Keyboard: N selects the next residue, O shows the focal plane.
    // Without a window manager nothing gives the window the keyboard focus but us.
    xdotool(&display, &["windowfocus", "--sync", &window]);
    xdotool(&display, &["key", "n", "o"]);
    let next = (residue + 1) % structure.residues.len();
    let next = next.to_string();
    let stepped = wait_for(&state_path, "N to select the next residue", 30, |s| s.get("residues") == Some(&next));
    wait_for(&state_path, "O to show the focal plane", 30, |s| s.get("focal_plane").is_some_and(|v| v == "true"));
    assert_eq!(stepped["autofocus"], "true");

    // Shift + click adds the clicked residue; a click on the background clears.
    xdotool(&display, &["mousemove", "--window", &window, &x.to_string(), &y.to_string()]);
    // Held across frames, as a hand holds it (the app reads key state once a frame).
    xdotool(&display, &["keydown", "shift", "sleep", "0.5", "click", "1", "sleep", "0.5", "keyup", "shift"]);
    let both = format!("{next},{residue}");
    wait_for(&state_path, "shift + click to add a residue", 30, |s| s.get("residues") == Some(&both));

    // K takes the view as a movie keyframe, before and after F flies the camera to frame both
    // residues.
    xdotool(&display, &["key", "k"]);
    wait_for(&state_path, "K to add a keyframe", 30, |s| s.get("movie_keyframes").is_some_and(|v| v == "1"));
    xdotool(&display, &["key", "f"]);
    let picked = [next.parse::<usize>().unwrap(), residue];
    // The molecule opens as cartoon, whose residues' atoms are hidden (radius 0): F frames
    // their centres.
    let spheres = picked.iter().flat_map(|&r| {
        let range = structure.residues[r].atoms.clone();
        structure.atoms[range.start as usize..range.end as usize].iter().map(|a| (a.position, 0.0))
    });
    let (centre, _) = molfocus::interact::orbit::sphere_around(spheres).unwrap();
    wait_for(&state_path, "F to frame the selection", 30, |s| {
        let target: Vec<f32> = s["camera_target"].split(',').map(|v| v.parse().unwrap()).collect();
        bevy::math::Vec3::from_slice(&target).distance(centre) < 0.01
    });
    xdotool(&display, &["key", "k"]);
    wait_for(&state_path, "K to add a second keyframe", 30, |s| s.get("movie_keyframes").is_some_and(|v| v == "2"));

    // R flies back home, where the corner of the window shows only background.
    xdotool(&display, &["key", "r"]);
    wait_for(&state_path, "R to reset the view", 30, |s| s["camera_target"] == first["camera_target"]);
    xdotool(&display, &["mousemove", "--window", &window, "1270", "710", "click", "1"]);
    wait_for(&state_path, "a background click to clear the selection", 30, |s| {
        s.get("residues").is_some_and(|v| v == "-")
    });
}

#[test]
fn a_trajectory_plays_pauses_and_steps_from_the_keyboard() {
    let pdb = super::support::data("adk_open.pdb");
    let dcd = super::support::data("adk_dims.dcd");
    // Ambient occlusion on: the window works it out for each frame on a worker thread.
    let (viewer, _) =
        Viewer::start("playback", &[pdb.to_str().unwrap(), "--traj", dcd.to_str().unwrap(), "--ao", "on"]);
    let frame = |s: &HashMap<String, String>| s.get("frame").and_then(|f| f.parse::<usize>().ok());
    viewer.wait_for("the trajectory to open", |s| {
        s.get("trajectory_frames").is_some_and(|n| n == "98") && frame(s) == Some(1)
    });
    viewer.xdotool(&["mousemove", "--window", &viewer.window, "1270", "710"]);
    viewer.keys(&["space"]);
    viewer.wait_for("Space to play", |s| frame(s).is_some_and(|f| f >= 4));
    viewer.keys(&["space"]);
    let paused = viewer.wait_for("Space to pause", |s| s.get("playing").is_some_and(|p| p == "false"));
    std::thread::sleep(Duration::from_millis(800));
    let still = frame(&read_state(&viewer.state_path)).unwrap();
    assert!(still >= frame(&paused).unwrap(), "paused at {still}");
    std::thread::sleep(Duration::from_millis(800));
    assert_eq!(frame(&read_state(&viewer.state_path)), Some(still), "a paused trajectory stands still");
    viewer.keys(&["Home"]);
    viewer.wait_for("Home to go to frame 1", |s| frame(s) == Some(1));
    viewer.keys(&["period"]);
    viewer.wait_for(". to step forwards", |s| frame(s) == Some(2));
    viewer.keys(&["Right"]);
    viewer.wait_for("→ to step forwards", |s| frame(s) == Some(3));
    viewer.keys(&["comma"]);
    viewer.wait_for(", to step back", |s| frame(s) == Some(2));
    viewer.keys(&["End"]);
    viewer.wait_for("End to go to frame 98", |s| frame(s) == Some(98));
}

/// `--select` in VMD's language selects atoms in the real app: the state file names the typed
/// selection and the residues holding its atoms, and autofocus holds their centroid.
#[test]
fn a_typed_selection_of_atoms_selects_and_focuses_in_the_real_window() {
    use molfocus::selection::Selection;
    let text = "sidechain and within 6 of resid 42";
    let (viewer, _) = Viewer::start("typed", &["--aperture", "2", "--select", text]);
    let structure = load_bytes(DEFAULT_MOLECULE.0, DEFAULT_MOLECULE.1).unwrap().structure;
    let selection: Selection = text.parse().unwrap();
    let atoms = selection.atoms(&structure).unwrap();
    let residues: Vec<String> = atoms.residues(&structure).iter().map(u32::to_string).collect();
    let state = viewer.wait_for("the typed selection", |s| s.get("residues").is_some_and(|r| *r == residues.join(",")));
    assert_eq!(state["selection"], text);
    let sum = atoms.indices().map(|i| structure.atoms[i as usize].position).sum::<bevy::math::Vec3>();
    let centroid = depth_from_home(sum / atoms.len() as f32, &state);
    viewer.wait_for("autofocus on the selected atoms' centroid", |s| {
        s.get("autofocus_target").and_then(|t| t.parse::<f32>().ok()).is_some_and(|t| (t - centroid).abs() < 0.05)
    });
}

/// `--ss dssp` in the window: the selection words read DSSP's assignment, not the file's
/// SHEET records (the two differ on this NMR structure: 7 residues against 4).
#[test]
fn the_viewer_takes_secondary_structure_from_dssp_when_asked() {
    use molfocus::selection::Selection;
    let file = "tests/data/nmr_neopetrosiamide.pdb";
    let text = "helix or sheet";
    let mut structure = molfocus::structure::load_path(Path::new(file)).unwrap().structure;
    let selection: Selection = text.parse().unwrap();
    let residues = |structure: &Structure| -> String {
        let atoms = selection.atoms(structure).unwrap();
        atoms.residues(structure).iter().map(u32::to_string).collect::<Vec<_>>().join(",")
    };
    let from_records = residues(&structure);
    structure.secondary = Some(molfocus::secondary::dssp::assign(&structure));
    let from_dssp = residues(&structure);
    assert_ne!(from_records, from_dssp);
    let (viewer, _) = Viewer::start("dssp", &[file, "--ss", "dssp", "--select", text]);
    viewer.wait_for("the DSSP selection", |s| s.get("residues").is_some_and(|r| *r == from_dssp));
}

/// The centroid of the pixels of `png` right of `left` that are not the viewer's background,
/// and how many there are.
fn drawn_centroid(png: &Path, left: u32) -> (f64, f64, usize) {
    let image = image::open(png).unwrap().to_rgb8();
    let background = [18u8, 20, 24];
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for (x, y, p) in image.enumerate_pixels().filter(|(x, _, _)| *x > left) {
        if p.0.iter().zip(background).any(|(&c, b)| c.abs_diff(b) > 12) {
            (sx, sy, n) = (sx + x as f64 + 0.5, sy + y as f64 + 0.5, n + 1);
        }
    }
    (sx / n.max(1) as f64, sy / n.max(1) as f64, n)
}

/// Asserts the drawn pixels of `png` are centred in the part of a 1280 x 720 window right of
/// `inset`: within 5 % of that part's width (and of the height).
fn assert_centred_beside_panel(png: &Path, inset: f32, what: &str) {
    let (cx, cy, n) = drawn_centroid(png, inset.ceil() as u32 + 2);
    let free = 1280.0 - inset as f64;
    let centre = inset as f64 + free / 2.0;
    assert!(n > 500, "{what}: {n} pixels drawn beside the panel");
    assert!((cx - centre).abs() <= 0.05 * free, "{what}: drawn centroid x {cx:.0}, the free part's centre {centre:.0}");
    assert!((cy - 360.0).abs() <= 0.05 * 720.0, "{what}: drawn centroid y {cy:.0}");
}

#[test]
fn the_molecule_opens_centred_beside_the_panel_and_f_centres_the_selection_there() {
    // The first view, as --screenshot-ui saves the window, panel and all.
    let (_xvfb, display) = start_xvfb();
    let dir = std::env::temp_dir().join(format!("molfocus-window-{}-beside", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (shot, state_path) = (dir.join("first.png"), dir.join("state.txt"));
    let status = Command::new(env!("CARGO_BIN_EXE_molfocus"))
        .args(["--screenshot-ui", shot.to_str().unwrap(), "--state-file", state_path.to_str().unwrap()])
        .env("DISPLAY", &display)
        .env("XDG_RUNTIME_DIR", &dir)
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("molfocus runs");
    assert!(status.success(), "the viewer saves its screenshot and exits");
    let inset = number(&read_state(&state_path), "view_inset");
    assert!(inset > 150.0 && inset < 640.0, "the panel covers the window's left: {inset}");
    assert_centred_beside_panel(&shot, inset, "the first view");

    // F on a selection: only it is drawn, so its pixels are where its atoms project.
    let (viewer, _) =
        Viewer::start("frame", &["--style", "hidden", "--style", "spheres:resid 150", "--select", "resid 150"]);
    let structure = load_bytes(DEFAULT_MOLECULE.0, DEFAULT_MOLECULE.1).unwrap().structure;
    let range = structure.residues.iter().find(|r| r.number == 150).unwrap().atoms.clone();
    let atoms = &structure.atoms[range.start as usize..range.end as usize];
    let centroid = atoms.iter().map(|a| a.position).sum::<bevy::math::Vec3>() / atoms.len() as f32;
    viewer.keys(&["f"]);
    viewer.wait_for("F to frame the selection", |s| {
        let target: Vec<f32> = s["camera_target"].split(',').map(|v| v.parse().unwrap()).collect();
        bevy::math::Vec3::from_slice(&target).distance(centroid) < 1.5
    });
    // The flight lands and the frame after it is drawn.
    std::thread::sleep(Duration::from_secs(3));
    let framed = viewer.dir.join("framed.png");
    let out = tool("import")
        .args(["-window", "root", framed.to_str().unwrap()])
        .env("DISPLAY", &viewer.display)
        .output()
        .expect("ImageMagick's import runs");
    assert!(out.status.success(), "import: {}", String::from_utf8_lossy(&out.stderr));
    let inset = number(&read_state(&viewer.state_path), "view_inset");
    assert_centred_beside_panel(&framed, inset, "F on resid 150");
}

#[test]
fn ctrl_shift_clicks_on_two_atoms_measure_the_distance_between_them() {
    let (viewer, _) = Viewer::start("measure", &["--style", "spheres", "--dof", "off"]);
    let structure = load_bytes(DEFAULT_MOLECULE.0, DEFAULT_MOLECULE.1).unwrap().structure;
    // Two pixels over two different atoms, as the app reports what is under the pointer.
    let hovered_at = |x: u32, y: u32| {
        viewer.xdotool(&["mousemove", "--window", &viewer.window, "1270", "700"]);
        viewer.wait_for("the pointer to leave the molecule", |s| s.get("hovered").is_some_and(|h| h == "-"));
        viewer.xdotool(&["mousemove", "--window", &viewer.window, &x.to_string(), &y.to_string()]);
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(5) {
            if let Some(atom) = read_state(&viewer.state_path).get("hovered").and_then(|a| a.parse::<usize>().ok()) {
                return Some(atom);
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        None
    };
    let candidates = [(700, 360), (760, 300), (820, 420), (660, 250), (900, 330), (780, 480)];
    let mut picked: Vec<(u32, u32, usize)> = Vec::new();
    for (x, y) in candidates {
        if let Some(atom) = hovered_at(x, y).filter(|a| picked.iter().all(|p| p.2 != *a)) {
            picked.push((x, y, atom));
        }
        if picked.len() == 2 {
            break;
        }
    }
    assert_eq!(picked.len(), 2, "two atoms under the pointer: {picked:?}");
    // Modifier keys reach the window once it has the keyboard focus.
    viewer.xdotool(&["windowfocus", "--sync", &viewer.window]);
    for &(x, y, _) in &picked {
        viewer.xdotool(&["mousemove", "--window", &viewer.window, &x.to_string(), &y.to_string()]);
        viewer.xdotool(&["keydown", "ctrl+shift", "sleep", "0.5", "click", "1", "sleep", "0.5", "keyup", "ctrl+shift"]);
    }
    let [a, b] = [picked[0].2, picked[1].2].map(|i| structure.atoms[i].position.as_dvec3());
    let expected = a.distance(b);
    let state = viewer
        .wait_for("ctrl + shift + clicks to measure a distance", |s| s.get("distances").is_some_and(|d| d != "-"));
    let measured: f64 = state["distances"].parse().unwrap();
    assert!((measured - expected).abs() < 0.01, "measured {measured} Å, the atoms are {expected} Å apart");
    assert_eq!(state["residues"], "-", "measuring selects nothing");
}
