//! The `molfocus` binary: exit codes and messages for bad input, and a real headless render.

use super::support::{data, fails_with, molfocus};

#[test]
fn bad_inputs_exit_1_with_the_file_named() {
    let out = std::env::temp_dir().join(format!("molfocus-cli-never-written-{}.png", std::process::id()));
    let out = out.to_str().unwrap();
    fails_with(&["render", "does/not/exist.pdb", "-o", out], &["does/not/exist.pdb", "cannot read"]);
    let bad_gro = data("bad/missing_atomname.gro");
    fails_with(&["render", bad_gro.to_str().unwrap(), "-o", out], &["missing_atomname.gro:3:", "atom name missing"]);
    let dcd = data("bad/empty.dcd");
    fails_with(&["render", dcd.to_str().unwrap(), "-o", out], &["empty.dcd", "unknown file type"]);
    let count = data("bad/huge_count.gro");
    fails_with(&["render", count.to_str().unwrap(), "-o", out], &["huge_count.gro:2:", "announces 2147483647 atoms"]);
    // Garbage that once made a third-party reader panic: an error naming the line, no panic text.
    let garbage = std::env::temp_dir().join(format!("molfocus-cli-garbage-{}.pdb", std::process::id()));
    std::fs::write(&garbage, "ATOM  ***** CA   ALA A9999    1e300   2.000   3.000  1.00 20.00           C\n").unwrap();
    fails_with(&["render", garbage.to_str().unwrap(), "-o", out], &["garbage", ".pdb:1:", "no readable atom"]);
    std::fs::remove_file(garbage).unwrap();
    let pdb = data("adk_open.pdb");
    let pdb = pdb.to_str().unwrap();
    fails_with(&["render", pdb, "-o", out, "--fov", "0"], &["field of view"]);
    fails_with(&["render", pdb, "-o", out, "--eye", "1,2,3", "--target", "1,2,3"], &["same point"]);
    fails_with(&["render", pdb, "-o", out, "--width", "0"], &["image size"]);
    fails_with(&["render", pdb, "-o", out, "--radius-scale", "-1"], &["radius-scale"]);
    fails_with(
        &["render", pdb, "-o", out, "--width", "8000", "--supersample", "3"],
        &["supersampling 3 x 3", "24000x"],
    );
    fails_with(&["render", pdb, "-o", out, "--ao", "on", "--ao-radius", "1e9"], &["ambient occlusion radius"]);
    fails_with(&["render", pdb, "-o", out, "--ao-strength", "-1"], &["ambient occlusion strength"]);
    fails_with(&["render", pdb, "-o", out, "--outline", "--outline-width", "0"], &["--outline-width", "above 0"]);
    fails_with(&["render", pdb, "-o", out, "--outline", "--outline-depth-jump", "-1"], &["--outline-depth-jump"]);
    let dof = |extra: &[&'static str]| -> Vec<&str> {
        ["render", pdb, "-o", out, "--dof", "coverage"].into_iter().chain(extra.iter().copied()).collect()
    };
    fails_with(&dof(&["--aperture", "-1"]), &["aperture"]);
    fails_with(&dof(&["--focus-distance", "0"]), &["focus distance"]);
    fails_with(&dof(&["--focus-distance", "NaN"]), &["focus distance"]);
    fails_with(&dof(&["--f-number", "0"]), &["--f-number"]);
    fails_with(&dof(&["--samples", "0"]), &["--samples"]);
    fails_with(&dof(&["--samples", "100000000"]), &["--samples"]);
    fails_with(&dof(&["--focus", "A:42"]), &["--focus", "no chain identifiers"]);
    let lens_mask = |extra: &[&'static str]| -> Vec<&str> {
        ["render", pdb, "-o", out, "--dof", "lens-mask"].into_iter().chain(extra.iter().copied()).collect()
    };
    fails_with(&lens_mask(&["--samples", "257"]), &["--samples 257", "1..=256", "lens-mask"]);
    fails_with(&dof(&["--focus", "A:"]), &["--focus: selection \"A:\": unknown word \"A:\" at column 1"]);
    for usage in [&["--color", "rainbow"][..], &["--lens-mask-budget", "0"], &["--outline-width", "2"]] {
        let clap = molfocus(&[&["render", pdb, "-o", out][..], usage].concat());
        assert_eq!(clap.status.code(), Some(2), "clap reports usage errors with 2: {usage:?}");
    }
    assert!(!std::path::Path::new(out).exists());
}

#[test]
fn render_writes_the_png_it_is_asked_for() {
    let dir = std::env::temp_dir().join(format!("molfocus-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("adk.png");
    let pdb = data("adk_open.pdb");
    let options =
        ["--width", "200", "--height", "150", "--shading", "flat", "--background", "10,20,30", "--color", "chain"];
    let result = molfocus(&[&["render", pdb.to_str().unwrap(), "-o", out.to_str().unwrap()][..], &options].concat());
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let image = image::open(&out).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (200, 150));
    assert_eq!(image.get_pixel(0, 0).0, [10, 20, 30, 255], "background as given");
    // The image a headless renderer in this process draws of the same file and options (its
    // opening look: the cartoon), byte for byte.
    let mut scene = molfocus::cli::script::ScriptScene::open(&pdb).unwrap();
    let options: Vec<String> = options.iter().map(|o| o.to_string()).collect();
    let frame = scene.render(&options).unwrap();
    assert!(frame.to_image() == image, "the command line's PNG is the headless frame");
    assert!(image.pixels().filter(|p| p.0 != [10, 20, 30, 255]).count() > 1000, "the molecule is drawn");
    std::fs::remove_dir_all(dir).unwrap();
}

/// A lens-mask render says what it counted, and warns when its pool was too small.
#[test]
fn lens_mask_renders_report_their_fragment_lists() {
    let out = std::env::temp_dir().join(format!("molfocus-cli-lens-mask-{}.png", std::process::id()));
    let pdb = data("adk_open.pdb");
    let render = |budget: &str| {
        let args = ["render", pdb.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "160", "--height", "90"];
        let lens = ["--dof", "lens-mask", "--aperture", "30", "--lens-mask-budget", budget];
        let run = molfocus(&[&args[..], &lens[..]].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        String::from_utf8_lossy(&run.stderr).into_owned()
    };
    let roomy = render("64");
    assert!(roomy.contains("molfocus: lens-mask: ") && roomy.contains(" 0 pixels degraded"), "{roomy}");
    let starved = render("1");
    assert!(starved.contains("warning: lens-mask:") && starved.contains("--lens-mask-budget"), "{starved}");
    assert!(image::open(&out).is_ok());
    let _ = std::fs::remove_file(&out);
}

#[test]
fn a_trajectory_frame_renders_where_its_atoms_moved() {
    let dir = std::env::temp_dir().join(format!("molfocus-traj-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pdb = data("adk_open.pdb");
    let dcd = data("adk_dims.dcd");
    let render = |frame: &str| {
        let out = dir.join(format!("frame{frame}.png"));
        let args = ["render", pdb.to_str().unwrap(), "--traj", dcd.to_str().unwrap(), "--frame", frame];
        // The same camera for both frames, so that only the atoms differ.
        let camera = ["--width", "160", "--height", "120", "--eye", "0,0,150", "--target", "0,0,0", "-o"];
        let run = molfocus(&[&args[..], &camera[..], &[out.to_str().unwrap()]].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        image::open(&out).unwrap().to_rgb8()
    };
    let (first, last) = (render("1"), render("98"));
    let changed = first.pixels().zip(last.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "only {changed} pixels differ between frames 1 and 98");
    fails_with(
        &["render", pdb.to_str().unwrap(), "--traj", dcd.to_str().unwrap(), "--frame", "99", "-o", "x.png"],
        &["--frame 99", "frames 1 to 98"],
    );
    let xtc = data("adk_oplsaa.xtc");
    fails_with(
        &["render", pdb.to_str().unwrap(), "--traj", xtc.to_str().unwrap(), "--frame", "1", "-o", "x.png"],
        &["adk_oplsaa.xtc", "47681", "3341"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `info` counts waters and ions instead of listing them as a chain's residues, prints the
/// secondary structure of the polymer alone, and folds it: the water box in a few short lines.
#[test]
fn info_summarises_solvent_in_short_lines() {
    let text = |file: &str| {
        let out = molfocus(&["info", data(file).to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    for file in ["writers/water_box_gemmi.pdb.gz", "adk_oplsaa.gro", "adk_open.pdb"] {
        let summary = text(file);
        assert!(summary.lines().count() < 20, "{file}:\n{summary}");
        assert!(summary.lines().all(|l| l.chars().count() <= 100), "{file}:\n{summary}");
    }
    assert!(text("writers/water_box_gemmi.pdb.gz").contains("solvent: 44,101 waters\n"));
    // adenylate kinase's 214 residues and their 214 letters, then its solvent, counted from the
    // file (11,084 SOL residues and 4 NA+).
    let adk = text("adk_oplsaa.gro");
    assert!(adk.contains("214 residues (1 to 214), 3341 atoms, and 11,088 solvent residues"), "{adk}");
    let letters: usize =
        adk.lines().filter(|l| l.starts_with("    ")).map(|l| l.trim().split(' ').next().unwrap().len()).sum();
    assert_eq!(letters, 214, "{adk}");
    assert!(adk.contains("solvent: 11,084 waters, 4 NA+"), "{adk}");
    assert!(adk.contains("periodic box: 80.017 x 80.017 x 80.017 Å, angles 60.00 60.00 90.00 degrees"), "{adk}");
    let out = molfocus(&["info", data("adk_oplsaa.gro").to_str().unwrap(), "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (json["waters"].clone(), json["ions"].clone()),
        (serde_json::json!(11084), serde_json::json!({"NA+": 4}))
    );
    assert_eq!(json["hetero"], serde_json::json!({}));
    assert!((json["cell"][5].as_f64().unwrap() - 90.0).abs() < 1e-3, "{}", json["cell"]);
    assert!(text("adk_open.pdb").contains("solvent: none"));
    assert!(!text("writers/cryo_em_cell.pdb").contains("periodic box"), "a 1 Å CRYST1 is no box");
}

/// The benchmarks read the repository's test files; run elsewhere (or pointed at a folder
/// without them) they say which file they need and how to give it.
#[test]
fn benchmarks_name_the_test_files_they_need() {
    fails_with(
        &["bench", "selections", "--data", "/nonexistent"],
        &["/nonexistent/adk_oplsaa.pdb: not found", "run `molfocus bench` from the repository's root, or give --data"],
    );
    fails_with(&["bench", "readers", "--data", "/nonexistent"], &["/nonexistent/adk_open.pdb: not found"]);
}

/// `info --distance` names a selection that selects nothing, and takes exactly two.
#[test]
fn info_distance_names_what_it_cannot_measure() {
    let pdb = data("adk_open.pdb");
    let pdb = pdb.to_str().unwrap();
    fails_with(
        &["info", pdb, "--distance", "resname XYZ", "resid 10"],
        &["--distance", "\"resname XYZ\" selects no atom"],
    );
    let out = molfocus(&["info", pdb, "--distance", "resid 10"]);
    assert!(!out.status.success(), "one selection is not a distance");
    let out = molfocus(&["info", pdb, "--distance", "resid 10 and name CA", "resid 10 and name CA"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains(": 0.000 Å"), "{}", String::from_utf8_lossy(&out.stdout));
}

/// `render --depth` writes the view depth as NumPy's .npy, the values the headless renderer
/// gives (`render_with_depth`, as Python's `depth=True` has them), and an unwritable depth file
/// is an error naming it.
#[test]
fn render_writes_the_view_depth_it_is_asked_for() {
    let dir = std::env::temp_dir().join(format!("molfocus-cli-depth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (png, npy) = (dir.join("adk.png"), dir.join("adk.npy"));
    let pdb = data("adk_open.pdb");
    let options = ["--width", "120", "--height", "90", "--style", "licorice", "--dof", "coverage", "--f-number", "2"];
    let files = ["-o", png.to_str().unwrap(), "--depth", npy.to_str().unwrap()];
    let result = molfocus(&[&["render", pdb.to_str().unwrap()][..], &files, &options].concat());
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let bytes = std::fs::read(&npy).unwrap();
    let header_end = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..header_end]).unwrap();
    assert!(header.contains("'descr': '<f4'") && header.contains("'shape': (90, 120)"), "{header}");
    let depth: Vec<f32> =
        bytes[header_end..].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    let mut scene = molfocus::cli::script::ScriptScene::open(&pdb).unwrap();
    let owned: Vec<String> = options.iter().map(|o| o.to_string()).collect();
    let (frame, expected) = scene.render_with_depth(&owned).unwrap();
    assert!(image::open(&png).unwrap().to_rgba8() == frame.to_image(), "the PNG is the mode's image");
    assert_eq!(depth.len(), expected.len());
    assert!(
        depth.iter().zip(&expected).all(|(a, b)| a.to_bits() == b.to_bits()),
        "the file holds the renderer's depth"
    );
    let drawn: Vec<f32> = depth.iter().copied().filter(|d| !d.is_nan()).collect();
    assert!(drawn.len() > 1000 && drawn.len() < depth.len(), "the molecule and the background");
    assert!(drawn.iter().all(|&d| d > 10.0 && d < 500.0), "depths in Å in front of the camera");
    let missing = dir.join("no/such/dir/adk.npy");
    let files = ["-o", png.to_str().unwrap(), "--depth", missing.to_str().unwrap()];
    fails_with(
        &[&["render", pdb.to_str().unwrap()][..], &files, &options[..2]].concat(),
        &["no/such/dir/adk.npy", "cannot write the depth"],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// `--look illustrative` is its parts: a white background, outlines, flat shading and
/// occlusion, byte for byte; an option given with it wins.
#[test]
fn the_illustrative_look_is_its_options() {
    let dir = std::env::temp_dir().join(format!("molfocus-cli-look-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pdb = data("adk_open.pdb");
    let render = |name: &str, options: &[&str]| {
        let out = dir.join(name);
        let args = ["render", pdb.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "160", "--height", "90"];
        let run = molfocus(&[&args[..], options].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read(out).unwrap()
    };
    let look = render("look.png", &["--look", "illustrative"]);
    let parts = render("parts.png", &["--background", "255,255,255", "--outline", "--shading", "flat", "--ao", "on"]);
    assert!(look == parts, "the look is its parts");
    assert!(look != render("plain.png", &["--background", "255,255,255", "--shading", "flat"]), "it outlines");
    let black = render("black.png", &["--look", "illustrative", "--background", "0,0,0"]);
    assert_eq!(
        image::load_from_memory(&black).unwrap().to_rgba8().get_pixel(0, 0).0,
        [0, 0, 0, 255],
        "--background wins"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
