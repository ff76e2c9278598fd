//! Residue selections against real files, and `--focus` putting the focal plane on them.

use super::support::data;
use bevy::math::Vec3;
use molfocus::selection::{Selection, SelectionError};
use molfocus::structure::load_path;

#[test]
fn selections_resolve_on_files_with_and_without_chains() {
    let adk = load_path(&data("adk_open.pdb")).unwrap().structure;
    let sel: Selection = "42".parse().unwrap();
    let residues = sel.residues(&adk).unwrap();
    assert_eq!(residues.len(), 1);
    assert_eq!(adk.residues[residues[0] as usize].number, 42);
    // The centroid from the file's own columns, independently of the reader.
    let text = std::fs::read_to_string(data("adk_open.pdb")).unwrap();
    let atoms: Vec<Vec3> = text
        .lines()
        .filter(|l| l.starts_with("ATOM") && l[22..26].trim() == "42")
        .map(|l| {
            Vec3::new(
                l[30..38].trim().parse().unwrap(),
                l[38..46].trim().parse().unwrap(),
                l[46..54].trim().parse().unwrap(),
            )
        })
        .collect();
    let expected = atoms.iter().copied().sum::<Vec3>() / atoms.len() as f32;
    assert!(sel.centroid(&adk).unwrap().distance(expected) < 1e-4);
    assert_eq!("40-50".parse::<Selection>().unwrap().residues(&adk).unwrap().len(), 11);
    assert_eq!("resname GLY".parse::<Selection>().unwrap().residues(&adk).unwrap().len(), 20);
    let Err(SelectionError::NotFound(message)) = "A:42".parse::<Selection>().unwrap().residues(&adk) else {
        panic!("A:42 does not exist in a file without chain identifiers");
    };
    assert!(message.contains("no chain identifiers"), "{message}");

    let cif = load_path(&data("4x8u.pdbx")).unwrap().structure;
    let sel: Selection = "H:60B".parse().unwrap();
    let found = sel.residues(&cif).unwrap();
    assert_eq!(found.len(), 1);
    assert_eq!(cif.residues[found[0] as usize].insertion_code, Some('B'));
    let Err(SelectionError::NotFound(message)) = "H:75".parse::<Selection>().unwrap().residues(&cif) else {
        panic!("H:75 is not in the extract");
    };
    assert!(message.contains("nearest: H:"), "{message}");
}

#[test]
fn focus_on_a_residue_is_the_view_depth_of_its_centroid() {
    use molfocus::optics::LookAt;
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
