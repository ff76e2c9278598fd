//! DSSP against mkdssp 4.x: the committed assignments of tests/data/dssp (52 PDB chains and
//! three files of tests/data), residue by residue.

use super::support::data;
use molfocus::secondary::dssp;
use molfocus::structure::{SecondaryStructure, load_path};
use std::collections::HashMap;

fn three_state(letter: char) -> char {
    match letter {
        'H' | 'G' | 'I' => 'H',
        'E' | 'B' => 'E',
        _ => '-',
    }
}

#[test]
fn dssp_agrees_with_mkdssp_on_real_chains() {
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("dssp/mkdssp.json")).unwrap()).unwrap();
    let (mut residues, mut same8, mut same3) = (0usize, 0usize, 0usize);
    let mut report = Vec::new();
    for (name, expected) in truth["files"].as_object().unwrap() {
        let structure = load_path(&data(name)).unwrap().structure;
        let ours = dssp::assign(&structure);
        let by_key: HashMap<(String, i32, String), SecondaryStructure> = structure
            .residues
            .iter()
            .zip(&ours)
            .map(|(r, &ss)| {
                let chain = structure.chain_of(r).id.clone();
                let chain = if chain.is_empty() { "A".to_string() } else { chain };
                ((chain, r.number, r.insertion_code.map(String::from).unwrap_or_default()), ss)
            })
            .collect();
        let (mut n, mut s8, mut s3) = (0, 0, 0);
        for residue in expected["residues"].as_array().unwrap() {
            let key = (
                residue["chain"].as_str().unwrap().to_string(),
                residue["number"].as_i64().unwrap() as i32,
                residue["icode"].as_str().unwrap().to_string(),
            );
            let theirs = residue["ss"].as_str().unwrap().chars().next().unwrap();
            let mine = by_key.get(&key).map_or('?', |ss| ss.letter());
            n += 1;
            s8 += (mine == theirs) as usize;
            s3 += (three_state(mine) == three_state(theirs)) as usize;
        }
        report.push(format!("{name}: {s8}/{n} 8-state, {s3}/{n} 3-state"));
        (residues, same8, same3) = (residues + n, same8 + s8, same3 + s3);
    }
    let (q8, q3) = (same8 as f64 / residues as f64, same3 as f64 / residues as f64);
    println!("{}\nall: {residues} residues, 8-state {q8:.4}, 3-state {q3:.4}", report.join("\n"));
    assert!(residues > 7_000, "{residues} residues");
    assert!(q8 >= 0.97 && q3 >= 0.98, "8-state {q8:.4}, 3-state {q3:.4}\n{}", report.join("\n"));
}

/// `--ss`: the file's records or DSSP, in `info` and in what the selection words select.
#[test]
fn the_command_line_takes_the_secondary_structure_from_the_file_or_from_dssp() {
    use super::support::molfocus;
    let file = data("nmr_neopetrosiamide.pdb");
    let file = file.to_str().unwrap();
    let ss = |source: &str| {
        let out = molfocus(&["info", file, "--ss", source, "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (json["chains"][0]["ss"].as_str().unwrap().to_string(), json["ss_source"].as_str().unwrap().to_string())
    };
    // The file's SHEET records against mkdssp's reading (tests/data/dssp/mkdssp.json, where
    // the methionine sulfoxide is left out) and ours.
    assert_eq!(ss("file"), ("------------------EE-----EE-".to_string(), "file".to_string()));
    assert_eq!(ss("dssp"), ("---SSSSTTTTS-TTS--EEEETTEEE-".to_string(), "dssp".to_string()));
    // Showing only the strands shows different atoms by the two readings, in info and in a render.
    let dir = std::env::temp_dir().join(format!("molfocus-ss-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let render = |source: &str| {
        let out = dir.join(format!("{source}.png"));
        let run = molfocus(&[
            "render",
            file,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "64",
            "--supersample",
            "1",
            "--style",
            "hidden:not sheet",
            "--ss",
            source,
        ]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read(out).unwrap()
    };
    assert_ne!(render("file"), render("dssp"));
    let count = |source: &str| {
        let out = molfocus(&["info", file, "--select", "sheet", "--ss", source, "--json"]);
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()["residues"].as_u64().unwrap()
    };
    assert_eq!((count("file"), count("dssp")), (4, 7));
    let _ = std::fs::remove_dir_all(&dir);
}
