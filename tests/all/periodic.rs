//! Molecules whole across the periodic box (`--pbc`), against what MDAnalysis 2.11 writes of the
//! same frames (tests/data/pbc/make.py): the boxes each reader finds, the positions, and the
//! images `render` draws.

use super::support::{covered, data, fails_with, iou, molfocus};
use glam::Vec3;
use molfocus::pbc::PbcMode;
use molfocus::scene::Molecule;
use molfocus::structure::{UnitCell, load_path};
use std::path::Path;

fn molecule(name: &str) -> Molecule {
    Molecule::new(name, load_path(&data(name)).unwrap())
}

fn positions(molecule: &Molecule) -> Vec<Vec3> {
    molecule.structure.atoms.iter().map(|a| a.position).collect()
}

#[test]
fn every_reader_finds_the_box_mdanalysis_finds() {
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("pbc/cells.json")).unwrap()).unwrap();
    let cell_of = |name: &str| -> UnitCell {
        match name {
            "adk_oplsaa.xtc" | "tip125.dcd" => {
                let topology = if name == "tip125.dcd" { "pbc/tip125.pdb" } else { "adk_oplsaa.gro" };
                let path = if name == "tip125.dcd" { data("pbc/tip125.dcd") } else { data(name) };
                let mut trajectory = molecule(topology).open_trajectory(&path).unwrap();
                let mut frame = Vec::new();
                let info = trajectory.source.read_frame(0, &mut frame).unwrap();
                info.cell.unwrap_or_else(|| panic!("{name}: the frame states no box"))
            }
            _ => {
                let path = if name.starts_with("tip125") { format!("pbc/{name}") } else { name.to_string() };
                molecule(&path).structure.cell.unwrap_or_else(|| panic!("{name}: the file states no box"))
            }
        }
    };
    let files = expected.as_object().unwrap();
    assert_eq!(files.len(), 5);
    for (name, want) in files {
        let got = cell_of(name).lengths_angles();
        let want: Vec<f32> = want.as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
        for k in 0..6 {
            assert!(
                (got[k] - want[k]).abs() < 2e-3 * want[k].max(1.0),
                "{name}: {got:?} against MDAnalysis's {want:?}"
            );
        }
    }
    assert!(molecule("writers/cryo_em_cell.pdb").structure.cell.is_none(), "a 1 Å CRYST1 is a placeholder");
}

/// Positions agree to the GRO's precision (0.001 nm, rounded: 0.01 Å) where MDAnalysis and
/// molfocus move the same atoms by the same box vectors; one box vector off would be 80 Å.
fn assert_same_positions(what: &str, got: &[Vec3], reference: &Path) {
    let want = positions(&Molecule::new("reference", load_path(reference).unwrap()));
    assert_eq!(got.len(), want.len(), "{what}");
    let worst = got.iter().zip(&want).map(|(g, w)| g.distance(*w)).fold(0.0f32, f32::max);
    assert!(worst < 0.02, "{what}: an atom is {worst} Å from where MDAnalysis puts it");
}

#[test]
fn whole_and_centred_positions_are_mdanalysis_unwrap_center_in_box_and_wrap() {
    let whole: PbcMode = "whole".parse().unwrap();
    let centred: PbcMode = "center:protein".parse().unwrap();
    let gro = molecule("adk_oplsaa.gro");
    for (mode, reference) in [(&whole, "pbc/adk_oplsaa_whole.gro.xz"), (&centred, "pbc/adk_oplsaa_center.gro.xz")] {
        let shown = gro.clone().with_pbc(mode).unwrap();
        assert_same_positions(&format!("adk_oplsaa.gro --pbc {mode}"), &positions(&shown), &data(reference));
    }
    for (mode, frame, reference) in
        [(&whole, 5, "pbc/adk_oplsaa_xtc5_whole.gro.xz"), (&centred, 10, "pbc/adk_oplsaa_xtc10_center.gro.xz")]
    {
        let mut trajectory = gro.clone().with_pbc(mode).unwrap().open_trajectory(&data("adk_oplsaa.xtc")).unwrap();
        let mut got = Vec::new();
        trajectory.source.read_frame(frame - 1, &mut got).unwrap();
        assert_same_positions(&format!("adk_oplsaa.xtc frame {frame} --pbc {mode}"), &got, &data(reference));
    }
    // A CHARMM DCD's triclinic unit cells (gamma 44 degrees), waters cut by the box.
    let waters = molecule("pbc/tip125.pdb").with_pbc(&whole).unwrap();
    let mut trajectory = waters.open_trajectory(&data("pbc/tip125.dcd")).unwrap();
    let mut got = Vec::new();
    trajectory.source.read_frame(6, &mut got).unwrap();
    assert_same_positions("tip125.dcd frame 7 --pbc whole", &got, &data("pbc/tip125_whole_f7.pdb"));
}

/// `render --pbc MODE` draws what `render` draws of MDAnalysis's file of the same frame made
/// the same way, with the default camera (silhouette IoU at least 0.99).
#[test]
fn render_pbc_draws_what_mdanalysis_writes() {
    let dir = std::env::temp_dir().join(format!("molfocus-pbc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let common = ["--width", "320", "--height", "180", "--style", "spheres", "--ao", "off", "--dof", "off"];
    let common = [&common[..], &["--supersample", "1"]].concat();
    let render = |name: &str, args: &[&str]| {
        let out = dir.join(format!("{name}.png"));
        let run = molfocus(&[&["render"][..], args, &["-o", out.to_str().unwrap()], &common].concat());
        let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
        assert!(run.status.success(), "{name}: {stderr}");
        (covered(&std::fs::read(&out).unwrap()).2, stderr)
    };
    let (gro, xtc, dcd) = (data("adk_oplsaa.gro"), data("adk_oplsaa.xtc"), data("pbc/tip125.dcd"));
    let (gro, xtc, dcd) = (gro.to_str().unwrap(), xtc.to_str().unwrap(), dcd.to_str().unwrap());
    let tip125 = data("pbc/tip125.pdb");
    let cases: [(&str, Vec<&str>, &str); 4] = [
        ("gro-whole", vec![gro, "--pbc", "whole"], "pbc/adk_oplsaa_whole.gro.xz"),
        ("gro-center", vec![gro, "--pbc", "center:protein"], "pbc/adk_oplsaa_center.gro.xz"),
        ("xtc-whole", vec![gro, "--traj", xtc, "--frame", "5", "--pbc", "whole"], "pbc/adk_oplsaa_xtc5_whole.gro.xz"),
        (
            "dcd-whole",
            vec![tip125.to_str().unwrap(), "--traj", dcd, "--frame", "7", "--pbc", "whole"],
            "pbc/tip125_whole_f7.pdb",
        ),
    ];
    for (name, args, reference) in cases {
        let (shown, stderr) = render(name, &args);
        assert!(!stderr.contains("cross the periodic box"), "{name}: made whole, nothing to warn of: {stderr}");
        let reference = data(reference);
        let (want, _) = render(&format!("{name}-mdanalysis"), &[reference.to_str().unwrap()]);
        let overlap = iou(&shown, &want);
        assert!(overlap >= 0.99, "{name}: IoU {overlap:.4} against MDAnalysis's frame");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cut_molecule_is_noted_once_and_a_box_less_file_says_it_has_no_box() {
    let gro = data("adk_oplsaa.gro");
    let dir = std::env::temp_dir().join(format!("molfocus-pbc-note-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("a.png");
    let small = ["--width", "64", "--height", "36", "--supersample", "1", "--ao", "off", "-o", out.to_str().unwrap()];
    let run = molfocus(&[&["render", gro.to_str().unwrap()][..], &small].concat());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert_eq!(stderr.matches("cross the periodic box").count(), 1, "{stderr}");
    // Told once per molecule: a script's next image of it (a clone) says nothing again.
    let cut = molecule("adk_oplsaa.gro");
    assert!(cut.take_pbc_note().is_some_and(|n| n.contains("1 molecule(s) cross the periodic box")));
    assert_eq!(cut.clone().take_pbc_note(), None);
    assert!(stderr.contains("--pbc whole"), "{stderr}");
    let pdb = data("writers/cryo_em_cell.pdb");
    let run = molfocus(&[&["render", pdb.to_str().unwrap(), "--pbc", "whole"][..], &small].concat());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success() && stderr.contains("states no periodic box"), "{stderr}");
    let run = molfocus(&["render", gro.to_str().unwrap(), "--pbc", "wrap", "-o", "x.png"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("--pbc wrap: expected whole"), "{stderr}");
    fails_with(
        &["render", gro.to_str().unwrap(), "--pbc", "center:resname XYZ", "-o", "x.png"],
        &["--pbc center:resname XYZ"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Boxes no simulation writes (a 5 Å box around a protein, a box of 10^30 nm, NaN, a flat one)
/// are refused as boxes or make a bounded, finite mess: never a panic, a hang or a NaN.
#[test]
fn hostile_boxes_cost_bounded_work_and_stay_finite() {
    let text = std::fs::read_to_string(data("adk_oplsaa.gro")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // The protein's 3,341 atoms, with a box line of our choosing.
    let protein = |box_line: &str| {
        let mut gro = String::from("protein\n 3341\n");
        lines[2..2 + 3341].iter().for_each(|l| gro.push_str(&format!("{l}\n")));
        gro + box_line + "\n"
    };
    let whole: PbcMode = "whole".parse().unwrap();
    let centred: PbcMode = "center:protein".parse().unwrap();
    for (what, box_line, is_box) in [
        ("a 5 Å box", "   0.50000   0.50000   0.50000", true),
        (
            "a needle",
            "   0.20000   0.20000   9.00000   0.00000   0.00000   0.00000   0.00000   0.19000   0.00000",
            true,
        ),
        ("10^30 nm", "   1e30   1e30   1e30", false),
        ("NaN", "   nan   nan   nan", false),
        ("flat", "   5.00000   5.00000   0.00000", false),
    ] {
        let gro = protein(box_line);
        let molecule =
            Molecule::new("hostile.gro", molfocus::structure::load_bytes("hostile.gro", gro.as_bytes()).unwrap());
        assert_eq!(molecule.structure.cell.is_some(), is_box, "{what}");
        let start = std::time::Instant::now();
        for mode in [&whole, &centred] {
            let shown = molecule.clone().with_pbc(mode).unwrap();
            assert!(shown.structure.atoms.iter().all(|a| a.position.is_finite()), "{what} --pbc {mode}");
        }
        let _ = molecule.take_pbc_note();
        assert!(start.elapsed() < std::time::Duration::from_secs(20), "{what}: {:?}", start.elapsed());
    }
}
