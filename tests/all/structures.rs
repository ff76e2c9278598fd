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
    assert!(loaded.warnings.is_empty(), "REMARKs without numbers are no reason to warn: {:?}", loaded.warnings);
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

/// Each committed file as bzip2, xz and zstd write it (their C tools, `compressed/make.sh`) and
/// as gzip (flate2) opens with the plain file's atoms, where they are; named without a
/// compression extension too (the magic bytes tell), and as trajectories frame for frame.
#[test]
fn every_compressed_variant_opens_as_the_plain_file() {
    use std::io::Write;
    let dir = std::env::temp_dir().join(format!("molfocus-compressed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for file in ["adk_open.pdb", "4x8u.pdbx", "two_water_gro_multiframe.gro", "nmr_neopetrosiamide.pdb"] {
        let plain = load_path(&data(file)).unwrap().structure;
        let gz = dir.join(format!("{file}.gz"));
        let mut encoder =
            flate2::write::GzEncoder::new(std::fs::File::create(&gz).unwrap(), flate2::Compression::fast());
        encoder.write_all(&std::fs::read(data(file)).unwrap()).unwrap();
        encoder.finish().unwrap();
        let variants = ["bz2", "xz", "zst"].map(|ext| data(&format!("compressed/{file}.{ext}")));
        for path in variants.iter().chain([&gz]) {
            let loaded = load_path(path).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(loaded.structure.atoms, plain.atoms, "{}", path.display());
            assert_eq!(loaded.structure.model_count, plain.model_count, "{}", path.display());
            // Named as if it were plain text: the first bytes tell.
            let renamed = dir.join(format!("renamed-{file}"));
            std::fs::copy(path, &renamed).unwrap();
            assert_eq!(load_path(&renamed).unwrap().structure.atoms, plain.atoms, "{}", path.display());
            if plain.model_count > 1 || file.ends_with(".gro") {
                let atoms = plain.atoms.len();
                let mut expected = molfocus::trajectory::open(&data(file), atoms).unwrap();
                let mut opened = molfocus::trajectory::open(path, atoms).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(opened.source.frame_count(), expected.source.frame_count(), "{}", path.display());
                let (mut a, mut b) = (Vec::new(), Vec::new());
                for frame in [0, expected.source.frame_count() - 1] {
                    expected.source.read_frame(frame, &mut a).unwrap();
                    opened.source.read_frame(frame, &mut b).unwrap();
                    assert_eq!(a, b, "{} frame {frame}", path.display());
                }
            }
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// MDAnalysisTests' own bzip2 files, with the atom counts MDAnalysis 2.11 reads from them
/// (`cryst_then_model.pdb.bz2` is in truth a tar of one PDB file, which both read through).
#[test]
fn mdanalysis_bzip2_files_open_with_its_atom_counts() {
    let files = [
        ("6msm.pdb.bz2", 9703),
        ("villin_folded.gro.bz2", 10940),
        ("mdanalysis_test.gro.bz2", 5),
        ("cryst_then_model.pdb.bz2", 4),
    ];
    for (file, atoms) in files {
        let loaded = load_path(&data(&format!("compressed/{file}"))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded.structure.atoms.len(), atoms, "{file}");
    }
}

/// Bombs and streams cut short, in each format: refused at once, naming the file and format.
#[test]
fn compressed_bombs_and_truncated_streams_are_refused_quickly() {
    use molfocus::compression::{Codec, compress};
    let dir = std::env::temp_dir().join(format!("molfocus-bombs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read(data("adk_open.pdb")).unwrap();
    let blanks = vec![b' '; 1 << 20];
    for codec in Codec::ALL {
        let bomb = dir.join(format!("bomb.pdb.{}", codec.extension()));
        std::fs::write(&bomb, compress(codec, &blanks).unwrap().repeat(1024)).unwrap();
        let cut = dir.join(format!("cut.gro.{}", codec.extension()));
        let whole = compress(codec, &text).unwrap();
        std::fs::write(&cut, &whole[..whole.len() * 2 / 3]).unwrap();
        for (path, needle) in [(&bomb, "decompression bomb"), (&cut, "not a complete")] {
            let started = std::time::Instant::now();
            let err = load_path(path).unwrap_err().to_string();
            assert!(started.elapsed().as_secs_f32() < 1.0, "{err}: {:?}", started.elapsed());
            assert!(err.starts_with(&path.display().to_string()), "{err}");
            assert!(err.contains(needle) && err.contains(codec.name()), "{err}");
        }
        let traj = molfocus::trajectory::open(&cut, 3341).unwrap_err().to_string();
        assert!(traj.contains("cut.gro") && traj.contains("not a complete"), "{traj}");
    }
    let zip = dir.join("archive.pdb");
    std::fs::write(&zip, b"PK\x03\x04\x14\x00\x00\x00 a zip archive").unwrap();
    let err = load_path(&zip).unwrap_err().to_string();
    assert!(err.contains("archive.pdb") && err.contains("a zip archive") && err.contains("does not read"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_files_give_clear_errors() {
    let gro = load_path(&data("bad/missing_atomname.gro")).unwrap_err().to_string();
    assert!(gro.contains("missing_atomname.gro:3:") && gro.contains("atom name missing"), "{gro}");

    // A malformed CONECT record costs its bonds, with a warning naming its line.
    let loaded = load_path(&data("bad/conect_error.pdb")).unwrap();
    assert_eq!(loaded.structure.atoms.len(), 9);
    assert!(loaded.structure.bonds.is_empty());
    assert!(loaded.warnings.iter().any(|w| w.contains("CONECT") && w.contains("line 10")), "{:?}", loaded.warnings);

    let garbage = load_path(&data("bad/garbage_atom.pdb")).unwrap();
    assert_eq!(garbage.structure.atoms.len(), 2, "the good records around it are read");
    assert!(garbage.warnings.iter().any(|w| w.contains("line 2 skipped")), "{:?}", garbage.warnings);

    let count = load_path(&data("bad/huge_count.gro")).unwrap_err().to_string();
    assert!(count.contains("huge_count.gro:2: line 2 announces 2147483647 atoms"), "{count}");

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

/// What real writers produce for more atoms than PDB's columns hold, read back to the same
/// 132,303 atoms and 44,101 distinct residues: gemmi's hybrid-36 numbers, mdtraj's numbers
/// modulo 100,000 and 10,000, VMD's starred serials, and gemmi's mmCIF of the same box.
#[test]
fn large_systems_from_every_writer() {
    let gemmi = load_path(&data("writers/water_box_gemmi.pdb.gz")).unwrap();
    assert!(gemmi.warnings.is_empty(), "{:?}", gemmi.warnings);
    let reference = &gemmi.structure;
    assert_eq!((reference.atoms.len(), reference.residues.len()), (132_303, 44_101));
    let numbers: Vec<i32> = reference.residues.iter().map(|r| r.number).collect();
    assert_eq!(numbers, (1..=44_101).collect::<Vec<_>>(), "hybrid-36 residue numbers past 9999");
    assert_eq!(element_counts(reference)["O"], 44_101);
    assert_eq!(reference.chains.len(), 1);

    let same_atoms = |other: &molfocus::structure::Structure, what: &str| {
        assert_eq!(other.atoms.len(), 132_303, "{what}");
        assert_eq!(other.residues.len(), 44_101, "{what}");
        for (a, b) in reference.atoms.iter().zip(&other.atoms) {
            assert_eq!((a.position, a.element), (b.position, b.element), "{what}");
        }
        let numbers: Vec<i32> = other.residues.iter().map(|r| r.number).collect();
        assert_eq!(numbers, (1..=44_101).collect::<Vec<_>>(), "{what}: residue numbers unwrapped");
    };
    let mdtraj = load_path(&data("writers/water_box_mdtraj.pdb.gz")).unwrap();
    same_atoms(&mdtraj.structure, "mdtraj");
    let cif = load_path(&data("writers/water_box_gemmi.cif.gz")).unwrap();
    assert_eq!(cif.format, Format::Mmcif);
    same_atoms(&cif.structure, "gemmi mmCIF");

    // VMD writes `*****` for serials past 99,999.
    let text = gemmi_text();
    let starred: String = text
        .lines()
        .map(|l| {
            let past = l.starts_with("HETATM") && l.as_bytes()[6].is_ascii_uppercase();
            if past { format!("{}*****{}\n", &l[..6], &l[11..]) } else { format!("{l}\n") }
        })
        .collect();
    let vmd = molfocus::structure::load_bytes("vmd.pdb", starred.as_bytes()).unwrap();
    same_atoms(&vmd.structure, "VMD");
    assert!(vmd.warnings.iter().any(|w| w.contains("32304 atom serial(s)")), "{:?}", vmd.warnings);
}

fn gemmi_text() -> String {
    use std::io::Read;
    let mut text = String::new();
    let gz = std::fs::read(data("writers/water_box_gemmi.pdb.gz")).unwrap();
    flate2::read::GzDecoder::new(&gz[..]).read_to_string(&mut text).unwrap();
    text
}

#[test]
fn cryo_em_cells_mdtraj_files_and_gemmi_mmcif() {
    let cryo = load_path(&data("writers/cryo_em_cell.pdb")).unwrap();
    let atom_lines = std::fs::read_to_string(data("writers/cryo_em_cell.pdb"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("ATOM"))
        .count();
    assert_eq!(cryo.structure.atoms.len(), atom_lines);

    // mdtraj guessed the elements of this element-less file itself (an alpha carbon `CA` became
    // calcium) and wrote its guesses into columns 77-78: the column is the file's word, and read.
    let mdtraj = load_path(&data("writers/adk_open_mdtraj.pdb")).unwrap();
    assert_eq!(mdtraj.structure.atoms.len(), 3341);
    assert_eq!(mdtraj.structure.residues.len(), 214);
    let columns: Vec<String> = std::fs::read_to_string(data("writers/adk_open_mdtraj.pdb"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("ATOM"))
        .map(|l| l[76..78].trim().to_ascii_uppercase())
        .collect();
    let read: Vec<String> = mdtraj.structure.atoms.iter().map(|a| a.element.symbol().to_ascii_uppercase()).collect();
    assert_eq!(read, columns);

    let cif = load_path(&data("writers/adk_oplsaa_gemmi.cif.gz")).unwrap();
    let pdb = load_path(&data("adk_oplsaa.pdb")).unwrap();
    // gemmi merged the residues that the PDB file's wrapped numbers repeat, so the same atoms
    // come in another order.
    let sorted = |s: &molfocus::structure::Structure| {
        let mut p: Vec<[u32; 3]> = s.atoms.iter().map(|a| a.position.to_array().map(f32::to_bits)).collect();
        p.sort_unstable();
        p
    };
    assert_eq!(cif.structure.atoms.len(), 47_681);
    assert_eq!(sorted(&cif.structure), sorted(&pdb.structure));
}

/// CHARMM and NAMD files name molecules by segment; `segid` selects them, and wrapped residue
/// numbers past 9999 stay distinct (adk_oplsaa.pdb writes residue 11302 as 1302).
#[test]
fn segments_and_wrapped_residue_numbers_select() {
    use molfocus::selection::Selection;
    let open = load_path(&data("adk_open.pdb")).unwrap().structure;
    assert_eq!(open.chains[0].segment, "4AKE");
    let segment: Selection = "segid 4AKE".parse().unwrap();
    assert_eq!(segment.residues(&open).unwrap().len(), 214);
    let prefixed: Selection = "4AKE:42".parse().unwrap();
    assert_eq!(prefixed.residues(&open).unwrap().len(), 1);

    let box_ = load_path(&data("adk_oplsaa.pdb")).unwrap().structure;
    let gro = load_path(&data("adk_oplsaa.gro")).unwrap().structure;
    let numbers = |s: &molfocus::structure::Structure| s.residues.iter().map(|r| r.number).collect::<Vec<_>>();
    assert_eq!(numbers(&box_), numbers(&gro), "the PDB's wrapped numbers equal the GRO's");
    let last: Selection = "11302".parse().unwrap();
    let found = last.residues(&box_).unwrap();
    assert_eq!(found.len(), 1);
    assert_eq!(box_.residues[found[0] as usize].name.as_str(), "NA+");
    assert_eq!("resid 1302".parse::<Selection>().unwrap().residues(&box_).unwrap().len(), 1);
}
