//! The readers against the real files in tests/data (counts computed independently from the
//! files' columns).

use super::support::data;
use molfocus::structure::{Element, Format, LoadError, load_path};
use std::collections::HashMap;

fn element_counts(s: &molfocus::structure::Structure) -> HashMap<&'static str, usize> {
    let mut counts = HashMap::new();
    for a in &s.atoms {
        *counts.entry(a.element.symbol()).or_default() += 1;
    }
    counts
}

#[test]
fn md_written_pdb_without_element_column() {
    let loaded = load_path(&data("adk_open.pdb")).unwrap();
    let s = &loaded.structure;
    assert_eq!(loaded.format, Format::Pdb);
    assert_eq!(s.atoms.len(), 3341);
    assert_eq!(s.residues.len(), 214);
    assert_eq!(s.chains.len(), 1);
    let counts = element_counts(s);
    assert_eq!(counts["C"], 1040);
    assert_eq!(counts["N"], 289);
    assert_eq!(counts["O"], 320);
    assert_eq!(counts["S"], 7);
    assert_eq!(counts["H"], 1685);
    assert_eq!(counts.len(), 5, "no calcium from CA, no mercury from HG: {counts:?}");
    let first = &s.atoms[0];
    assert_eq!((first.name.as_str(), first.element), ("N", Element::N));
    assert_eq!(first.position.to_array(), [-11.921, 26.307, 10.410]);
    assert_eq!(first.b_factor, 38.38);
    let r = s.residue_of(first);
    assert_eq!((r.name.as_str(), r.number), ("MET", 1));
    assert!(loaded.warnings.iter().any(|w| w.contains("REMARK")), "{:?}", loaded.warnings);
}

#[test]
fn solvated_system_and_its_gro_twin_agree() {
    let pdb = load_path(&data("adk_oplsaa.pdb")).unwrap().structure;
    let gro = load_path(&data("adk_oplsaa.gro")).unwrap();
    assert_eq!(gro.format, Format::Gro);
    let gro = gro.structure;
    assert_eq!(pdb.atoms.len(), 47681);
    assert_eq!(gro.atoms.len(), 47681);
    assert_eq!(pdb.residues.len(), 11302);
    assert_eq!(gro.residues.len(), 11302);
    // GRO stores nm with 3 decimals: the same atoms within 0.01 Å (+ rounding) after nm -> Å.
    let worst = pdb.atoms.iter().zip(&gro.atoms).map(|(a, b)| a.position.distance(b.position)).fold(0.0, f32::max);
    assert!(worst < 0.011, "worst disagreement {worst} Å");
    for (a, b) in pdb.atoms.iter().zip(&gro.atoms) {
        assert_eq!(a.element, b.element, "{} in {}", a.name, pdb.residue_of(a).name);
    }
    let counts = element_counts(&gro);
    assert_eq!(counts["Na"], 4);
    assert_eq!(counts["O"], 11404);
    assert_eq!(counts["X"], 11084, "TIP4P virtual sites (MW) are dummies");
    assert_eq!(gro.model_count, 1);
}

#[test]
fn mmcif_with_insertion_codes_and_pdbx_extension() {
    let loaded = load_path(&data("4x8u.pdbx")).unwrap();
    assert_eq!(loaded.format, Format::Mmcif);
    let s = &loaded.structure;
    assert_eq!(s.atoms.len(), 60);
    let codes: Vec<Option<char>> = s.residues.iter().map(|r| r.insertion_code).collect();
    for code in ['A', 'B', 'C', 'D'] {
        assert!(codes.contains(&Some(code)), "{codes:?}");
    }
    assert_eq!(s.residues.len(), 7);
    assert_eq!(s.atoms[0].element, Element::N);
}

#[test]
fn nmr_ensemble_loads_model_one() {
    let s = load_path(&data("nmr_neopetrosiamide.pdb")).unwrap().structure;
    assert_eq!(s.atoms.len(), 392);
    assert_eq!(s.residues.len(), 28);
    assert_eq!(s.model_count, 24);
    assert_eq!(s.chains[0].id, "A");
}

#[test]
fn multi_frame_gro() {
    let s = load_path(&data("two_water_gro_multiframe.gro")).unwrap().structure;
    assert_eq!(s.atoms.len(), 6);
    assert_eq!(s.residues.len(), 2);
    assert_eq!(s.model_count, 2);
    assert!((s.atoms[0].position.x - 2.30).abs() < 1e-5);
}

#[test]
fn gzip_by_extension() {
    use std::io::Write;
    let dir = std::env::temp_dir().join(format!("molfocus-gz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("adk.pdb.gz");
    let mut gz = flate2::write::GzEncoder::new(std::fs::File::create(&path).unwrap(), flate2::Compression::fast());
    gz.write_all(&std::fs::read(data("adk_open.pdb")).unwrap()).unwrap();
    gz.finish().unwrap();
    assert_eq!(load_path(&path).unwrap().structure.atoms.len(), 3341);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_files_give_clear_errors() {
    let gro = load_path(&data("bad/missing_atomname.gro")).unwrap_err().to_string();
    assert!(gro.contains("missing_atomname.gro:3:") && gro.contains("atom name missing"), "{gro}");

    // The malformed CONECT record is pdbtbx's to judge: an error naming the record, or
    // atoms with a warning; never a panic.
    match load_path(&data("bad/conect_error.pdb")) {
        Ok(loaded) => {
            assert_eq!(loaded.structure.atoms.len(), 9);
            assert!(!loaded.warnings.is_empty());
        }
        Err(e) => assert!(e.to_string().contains("conect_error.pdb"), "{e}"),
    }

    let missing = load_path(&data("no_such_file.pdb")).unwrap_err();
    assert!(matches!(missing, LoadError::Io { .. }));
    assert!(missing.to_string().contains("no_such_file.pdb"));

    let dcd = load_path(&data("bad/empty.dcd")).unwrap_err().to_string();
    assert!(dcd.contains("empty.dcd") && dcd.contains("unknown file type"), "{dcd}");
}

#[test]
fn truncated_and_corrupt_inputs_never_panic() {
    let text = std::fs::read_to_string(data("adk_open.pdb")).unwrap();
    for cut in [10, 500, 1000, 5000, 100_000, text.len() - 7] {
        let _ = molfocus::structure::load_bytes("cut.pdb", &text.as_bytes()[..cut]);
    }
    let gro = std::fs::read_to_string(data("two_water_gro_multiframe.gro")).unwrap();
    for cut in 0..gro.len() {
        let _ = molfocus::structure::load_bytes("cut.gro", &gro.as_bytes()[..cut]);
    }
    let cif = std::fs::read(data("4x8u.pdbx")).unwrap();
    for cut in (0..cif.len()).step_by(97) {
        let _ = molfocus::structure::load_bytes("cut.cif", &cif[..cut]);
    }
    let garbage: Vec<u8> = (0..4000u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
    for name in ["g.pdb", "g.cif", "g.gro", "g.pdb.gz"] {
        assert!(molfocus::structure::load_bytes(name, &garbage).is_err());
    }
}
