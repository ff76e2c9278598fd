//! Atom selections against real files: VMD's language against MDAnalysis's `select_atoms` (the
//! committed truth of tests/data/selections), the shorthands, `--focus` putting the focal plane
//! on them, `info --select`, and the `hidden` style leaving atoms out of every pass.

use super::support::{PdbColumns, atoms, data, fails_with, molfocus, pdb_columns};
use bevy::math::Vec3;
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{Lens, LookAt};
use molfocus::render::{DepthOfFieldSettings, DofMode};
use molfocus::representation::style::Representation;
use molfocus::scene::Molecule;
use molfocus::selection::{Selection, SelectionError};
use molfocus::structure::{Element, load_path};
use std::collections::HashMap;

fn indices_from_runs(runs: &[serde_json::Value]) -> Vec<u32> {
    runs.iter()
        .flat_map(|run| {
            let (first, last) = (run[0].as_u64().unwrap() as u32, run[1].as_u64().unwrap() as u32);
            first..=last
        })
        .collect()
}

#[test]
fn selections_select_what_mdanalysis_selects_on_three_real_files() {
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("selections/mdanalysis.json")).unwrap()).unwrap();
    let cases = truth["cases"].as_array().unwrap();
    assert!(cases.len() >= 75, "at least 25 expressions on each of three files");
    let mut structures = HashMap::new();
    let mut failures = Vec::new();
    for case in cases {
        let file = case["file"].as_str().unwrap();
        let structure = structures.entry(file).or_insert_with(|| load_path(&data(file)).unwrap().structure);
        let text = case["molfocus"].as_str().unwrap();
        let expected = indices_from_runs(case["runs"].as_array().unwrap());
        assert_eq!(expected.len() as u64, case["count"].as_u64().unwrap());
        let selection: Selection = text.parse().unwrap_or_else(|e| panic!("{text}: {e}"));
        let found: Vec<u32> = selection.evaluate(structure).indices().collect();
        if found != expected {
            failures.push(format!(
                "{file}: {text:?} selects {} atoms, MDAnalysis's {:?} {}",
                found.len(),
                case["mdanalysis"].as_str().unwrap(),
                expected.len()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn selections_resolve_on_files_with_and_without_chains() {
    let adk = load_path(&data("adk_open.pdb")).unwrap().structure;
    let sel: Selection = "42".parse().unwrap();
    let residues = sel.residues(&adk).unwrap();
    assert_eq!(residues.len(), 1);
    assert_eq!(adk.residues[residues[0] as usize].number, 42);
    // The centroids from the file's own columns, independently of the reader.
    let records = pdb_columns("adk_open.pdb");
    let centroid_of = |keep: &dyn Fn(&PdbColumns) -> bool| {
        let atoms: Vec<Vec3> = records.iter().filter(|r| keep(r)).map(|r| r.position).collect();
        (atoms.iter().copied().sum::<Vec3>() / atoms.len() as f32, atoms.len())
    };
    let (expected, _) = centroid_of(&|r| r.residue == 42);
    assert!(sel.centroid(&adk).unwrap().distance(expected) < 1e-4);
    // A centroid of atoms, not residues: the alpha carbons of 40-42.
    let (cas, count) = centroid_of(&|r| r.name == "CA" && (40..=42).contains(&r.residue));
    assert_eq!(count, 3);
    let ca_centroid = "40-42 and name CA".parse::<Selection>().unwrap().centroid(&adk).unwrap();
    assert!(ca_centroid.distance(cas) < 1e-4);
    assert_eq!("40-50".parse::<Selection>().unwrap().residues(&adk).unwrap().len(), 11);
    assert_eq!("resname GLY".parse::<Selection>().unwrap().residues(&adk).unwrap().len(), 20);
    let Err(SelectionError::Empty { hint, .. }) = "A:42".parse::<Selection>().unwrap().residues(&adk) else {
        panic!("A:42 does not exist in a file without chain identifiers");
    };
    assert!(hint.contains("no chain identifiers"), "{hint}");

    let cif = load_path(&data("4x8u.pdbx")).unwrap().structure;
    let sel: Selection = "H:60B".parse().unwrap();
    let found = sel.residues(&cif).unwrap();
    assert_eq!(found.len(), 1);
    assert_eq!(cif.residues[found[0] as usize].insertion_code, Some('B'));
    assert_eq!("chain H and resid 60B".parse::<Selection>().unwrap().residues(&cif).unwrap(), found);
    let Err(SelectionError::Empty { hint, .. }) = "H:75".parse::<Selection>().unwrap().residues(&cif) else {
        panic!("H:75 is not in the extract");
    };
    assert!(hint.contains("nearest: H:"), "{hint}");
}

#[test]
fn focus_on_a_residue_is_the_view_depth_of_its_centroid() {
    let adk = load_path(&data("adk_open.pdb")).unwrap().structure;
    let look = LookAt {
        eye: Vec3::new(-3.7, 9.6, 134.3),
        target: Vec3::new(-3.7, 9.6, 14.3),
        up: Vec3::Y,
        fov_y_degrees: 40.0,
    };
    let centroid = "42".parse::<Selection>().unwrap().centroid(&adk).unwrap();
    // Looking down -z: the view depth is the z distance from the eye.
    assert!((look.view_depth(centroid) - (134.3 - centroid.z)).abs() < 1e-3);
}

#[test]
fn info_prints_what_a_selection_selects_and_names_bad_ones() {
    let file = data("adk_open.pdb");
    let file = file.to_str().unwrap();
    let out = molfocus(&["info", file, "--select", "resid 1 to 3 and name CA", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The alpha carbons of residues 1-3, counted from the file's columns.
    let expected: Vec<u64> = pdb_columns("adk_open.pdb")
        .iter()
        .enumerate()
        .filter(|(_, r)| r.name == "CA" && (1..=3).contains(&r.residue))
        .map(|(i, _)| i as u64)
        .collect();
    assert_eq!(json["atoms"], 3);
    assert_eq!(json["residues"], 3);
    assert_eq!(json["indices"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap()).collect::<Vec<_>>(), expected);
    let out = molfocus(&["info", file, "--select", "water"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("selects no atom"));
    let out = molfocus(&["info", file]);
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("3341 atoms, 214 residues") && summary.contains("segid 4AKE"), "{summary}");
    fails_with(
        &["info", file, "--select", "protien and name CA"],
        &["unknown word \"protien\" at column 1 (did you mean \"protein\"?)"],
    );
    fails_with(&["render", file, "-o", "/dev/null", "--focus", "within 5 of"], &["a selection must follow \"of\""]);
    fails_with(&["render", file, "-o", "/dev/null", "--style", "licorice:resname HEM"], &["selects no atom"]);
}

/// Two carbons side by side in front of the camera; the second one hidden by a style rule
/// renders as the first one alone, in every mode (no shell, no lens sample, no occlusion).
#[test]
fn hidden_atoms_are_left_out_of_every_pass() {
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 40.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 30.0 };
    let pair = [(Element::C, Vec3::new(-2.0, 0.0, 0.0)), (Element::C, Vec3::new(2.5, 0.0, 3.0))];
    let one = [(Element::C, Vec3::new(-2.0, 0.0, 0.0))];
    let mut hide = Representation::default();
    hide.add("hidden:index 1").unwrap();
    let mut r = HeadlessRenderer::new(160, 120).unwrap();
    r.set_camera(&look).unwrap();
    let lens = Lens { focus_distance: 36.0, aperture_radius: 2.0 };
    for mode in [DofMode::Off, DofMode::Coverage, DofMode::Reference, DofMode::LensMask] {
        r.set_depth_of_field((mode != DofMode::Off).then(|| DepthOfFieldSettings::new(mode, lens, 16))).unwrap();
        r.set_style(Representation::default());
        r.set_molecule(Molecule::new("one", atoms(&one)));
        let alone = r.render().unwrap();
        r.set_molecule(Molecule::new("pair", atoms(&pair)));
        let both = r.render().unwrap();
        r.set_style(hide.clone());
        let hidden = r.render().unwrap();
        assert_ne!(both.rgba, alone.rgba, "{mode:?}: the second atom shows when drawn");
        assert_eq!(hidden.rgba, alone.rgba, "{mode:?}: a hidden atom leaves no trace");
    }
}
