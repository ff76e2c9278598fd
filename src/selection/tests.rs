use super::*;
use crate::structure::{Element, ShortName, StructureBuilder};

/// A hand-counted structure: chain A with ALA 1 (N CA C O CB HA), a modified residue MSE 2
/// (N CA C O CB SE), a lone CA of residue 3 (a trace); then chain B's water HOH 10 (OW HW1
/// HW2), a sodium ion NA 11, and a ligand ATP 12 (PG O1G C5') placed near ALA 1.
fn toy() -> Structure {
    let mut b = StructureBuilder::default();
    let atom = |b: &mut StructureBuilder, name: &str, element: Element, x: f32, beta: f32| {
        let pushed = b.push_atom(ShortName::new(name), element, Vec3::new(x, 0.0, 0.0), beta, false);
        pushed.occupancy = if name == "CB" { 0.5 } else { 1.0 };
    };
    b.begin_chain("A");
    b.begin_residue(ShortName::new("ALA"), 1, None);
    for (k, (name, e)) in [
        ("N", Element::N),
        ("CA", Element::C),
        ("C", Element::C),
        ("O", Element::O),
        ("CB", Element::C),
        ("HA", Element::H),
    ]
    .into_iter()
    .enumerate()
    {
        atom(&mut b, name, e, k as f32, 10.0 * k as f32);
    }
    b.begin_residue(ShortName::new("MSE"), 2, Some('B'));
    let se = Element::from_symbol("Se").unwrap();
    for (k, (name, e)) in
        [("N", Element::N), ("CA", Element::C), ("C", Element::C), ("O", Element::O), ("CB", Element::C), ("SE", se)]
            .into_iter()
            .enumerate()
    {
        atom(&mut b, name, e, 10.0 + k as f32, 0.0);
    }
    b.begin_residue(ShortName::new("GLY"), 3, None);
    atom(&mut b, "CA", Element::C, 20.0, 0.0);
    b.begin_chain_in_segment("B", "SOLV");
    b.begin_residue(ShortName::new("HOH"), 10, None);
    atom(&mut b, "OW", Element::O, 30.0, 0.0);
    atom(&mut b, "HW1", Element::H, 30.5, 0.0);
    atom(&mut b, "HW2", Element::UNKNOWN, 29.5, 0.0);
    b.begin_residue(ShortName::new("NA"), 11, None);
    atom(&mut b, "NA", Element::NA, 40.0, 0.0);
    b.begin_residue(ShortName::new("ATP"), 12, None);
    atom(&mut b, "PG", Element::P, 2.5, 0.0);
    atom(&mut b, "O1G", Element::O, 3.5, 0.0);
    atom(&mut b, "C5'", Element::C, 7.5, 0.0);
    b.finish(1)
}

fn select(structure: &Structure, text: &str) -> Vec<u32> {
    let selection: Selection = text.parse().unwrap_or_else(|e| panic!("{text}: {e}"));
    selection.evaluate(structure).indices().collect()
}

fn error(text: &str) -> String {
    text.parse::<Selection>().map(|s| s.to_string()).expect_err(text).to_string()
}

#[test]
fn words_fields_and_operators_select_what_their_definitions_say() {
    let s = toy();
    let cases: &[(&str, &[u32])] = &[
        ("all", &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]),
        ("none", &[]),
        // MSE counts as protein by its backbone; the lone CA does not.
        ("protein", &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]),
        ("backbone", &[0, 1, 2, 3, 6, 7, 8, 9]),
        ("sidechain", &[4, 5, 10, 11]),
        ("water", &[13, 14, 15]),
        ("waters", &[13, 14, 15]),
        ("ion", &[16]),
        ("hetero", &[12, 13, 14, 15, 16, 17, 18, 19]),
        ("ligand", &[12, 17, 18, 19]),
        // HW2 has no element: the name rule decides.
        ("hydrogen", &[5, 14, 15]),
        ("noh and chain B", &[13, 16, 17, 18, 19]),
        ("name CA", &[1, 7, 12]),
        ("name C*", &[1, 2, 4, 7, 8, 10, 12, 19]),
        ("name \"C.*\"", &[1, 2, 4, 7, 8, 10, 12, 19]),
        ("name \"C[AB]\" O", &[1, 3, 4, 7, 9, 10, 12]),
        ("name C5'", &[19]),
        ("name H?1", &[14]),
        ("resname ALA GLY", &[0, 1, 2, 3, 4, 5, 12]),
        ("resid 2", &[6, 7, 8, 9, 10, 11]),
        ("resid 2B", &[6, 7, 8, 9, 10, 11]),
        ("resid 2A", &[]),
        ("resid 1 to 3", &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]),
        ("resid 2:3 11", &[6, 7, 8, 9, 10, 11, 12, 16]),
        ("residue 0", &[0, 1, 2, 3, 4, 5]),
        ("index 0 19", &[0, 19]),
        ("index 17 to 100", &[17, 18, 19]),
        ("serial 1 20", &[0, 19]),
        ("chain B and not water", &[16, 17, 18, 19]),
        ("segid SOLV and name NA", &[16]),
        ("segname SOLV and ion", &[16]),
        ("element SE", &[11]),
        ("element se Na", &[11, 16]),
        ("altloc \"\" and resid 11", &[16]),
        ("x < 2", &[0, 1]),
        ("x >= 39.5", &[16]),
        ("x == 3", &[3]),
        ("x != 3 and resid 1", &[0, 1, 2, 4, 5]),
        ("beta > 25", &[3, 4, 5]),
        ("beta 10 to 20", &[1, 2]),
        ("occupancy < 1", &[4, 10]),
        ("mass > 30", &[11, 17]),
        ("mass > 20 and mass < 24", &[16]),
        // not binds tighter than and, and than or.
        ("not protein and name CA", &[12]),
        ("not (protein and name CA)", &[0, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]),
        ("name N or name O and resid 2", &[0, 6, 9]),
        ("(name N or name O) and resid 2", &[6, 9]),
        ("within 1 of index 13", &[13, 14, 15]),
        ("exwithin 1 of index 13", &[14, 15]),
        ("within 0.5 of resname ATP", &[2, 3, 4, 17, 18, 19]),
        ("exwithin 0.6 of resname ATP", &[2, 3, 4]),
        // within takes everything to its right as its argument, as in VMD.
        ("within 1 of name PG and resid 12", &[2, 3, 17, 18]),
        ("protein and within 1 of resname ATP", &[2, 3, 4]),
        ("same residue as index 7", &[6, 7, 8, 9, 10, 11]),
        ("same residue as within 0.6 of name PG", &[0, 1, 2, 3, 4, 5, 17, 18, 19]),
        ("same chain as index 16", &[13, 14, 15, 16, 17, 18, 19]),
        ("same resname as index 12", &[12]),
        ("same name as index 1", &[1, 7, 12]),
        ("same segid as index 0", &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]),
        ("same resid as resname NA", &[16]),
        // The shorthands are words of the language.
        ("A:2", &[6, 7, 8, 9, 10, 11]),
        ("A:2B and name CA", &[7]),
        ("A:1-2 and backbone", &[0, 1, 2, 3, 6, 7, 8, 9]),
        ("11", &[16]),
        ("10-11 and not hydrogen", &[13, 16]),
        ("B:12", &[17, 18, 19]),
        ("not 1-3 and not chain B", &[]),
    ];
    for &(text, expected) in cases {
        assert_eq!(select(&s, text), expected, "{text}");
    }
}

#[test]
fn canonical_texts_parse_back_to_the_same_expression() {
    for text in [
        "protein and name CA",
        "not not water",
        "name \"C.*\" O5' C* or resid 10 to 20 30:40 60B",
        "within 5 of resname ATP and noh or x > 3.5",
        "same residue as (within 3.5 of index 0 to 99) and not water",
        "(a:1 or B:2-4) and not (chain A or segid PROA)",
        "exwithin 2 of (protein or nucleic) and z <= -1.25",
        "beta != 0 and mass >= 12 and occupancy < 1",
    ] {
        let first: Selection = text.parse().unwrap();
        let canonical = first.expr().to_string();
        let again: Selection = canonical.parse().unwrap_or_else(|e| panic!("{canonical}: {e}"));
        assert_eq!(again.expr(), first.expr(), "{text} -> {canonical}");
        assert_eq!(first.to_string(), text, "Display keeps the text as typed");
    }
}

#[test]
fn errors_name_the_word_and_its_column() {
    assert_eq!(
        error("protien and name CA"),
        "selection \"protien and name CA\": unknown word \"protien\" at column 1 (did you mean \"protein\"?)"
    );
    assert_eq!(error("within 5 of"), "selection \"within 5 of\": a selection must follow \"of\"");
    assert!(error("name CA and").contains("a selection must follow \"and\""));
    assert!(error("name CA and resnam ALA").contains("\"resnam\" at column 13 (did you mean \"resname\"?)"));
    assert!(error("name").contains("\"name\" needs at least one value"));
    assert!(error("name and protein").contains("needs at least one value, found \"and\""));
    assert!(error("(protein").contains("\"(\" is not closed at column 1"));
    assert!(error("protein)").contains("closes nothing at column 8"));
    assert!(error("protein water").contains("expected \"and\" or \"or\" before \"water\" at column 9"));
    assert!(error("resid ten").contains("\"ten\" is not a number"));
    assert!(error("index 1.5").contains("whole numbers"));
    assert!(error("resid 20 to 10").contains("empty"));
    assert!(error("within x of protein").contains("not a distance"));
    assert!(error("within -1 of protein").contains("must be in"));
    assert!(error("within 5 protein").contains("expected \"of\""));
    assert!(error("same residue protein").contains("expected \"as\""));
    assert!(error("same beta as protein").contains("is not one of"));
    assert!(error("z >").contains("a number must follow \">\""));
    assert!(error("> 5").contains("must follow a numeric field"));
    assert!(error("name \"(\"").contains("does not read"));
    assert!(error("name ALA to GLY").contains("ranges (\"to\") take numbers"));
    assert!(error("").contains("empty"));
    assert!(error("and").contains("found \"and\""));
    // Where nothing is selected the error says so, with what the structure has.
    let s = toy();
    let empty = "resname HEM".parse::<Selection>().unwrap().atoms(&s).unwrap_err().to_string();
    assert_eq!(empty, "selection \"resname HEM\" selects no atom of this structure");
    let missing = "A:5".parse::<Selection>().unwrap().atoms(&s).unwrap_err().to_string();
    assert!(missing.contains("chains: A, B") && missing.contains("nearest: "), "{missing}");
    // No records, no complete protein helix: DSSP finds none, and helix selects nothing.
    assert!("helix".parse::<Selection>().unwrap().evaluate(&s).is_empty());
}

#[test]
fn long_and_deep_texts_are_refused_or_read_without_exhausting_anything() {
    let deep = format!("{}protein{}", "(".repeat(10_000), ")".repeat(10_000));
    assert!(error(&deep).contains(&format!("nests more than {MAX_DEPTH} levels")));
    assert!(error(&"not ".repeat(10_000)).contains("nests more than"));
    assert!(error(&"within 1 of ".repeat(1_000)).contains("nests more than"));
    let huge = "name CA or ".repeat(100_000) + "all";
    assert!(error(&huge).contains(&format!("at most {MAX_TEXT} are read")));
    // A long flat list is fine: and/or are n-ary, evaluation is a binary search per atom.
    let s = toy();
    let many = format!("index {}", (0..8000).map(|i| i.to_string()).collect::<Vec<_>>().join(" "));
    assert_eq!(select(&s, &many).len(), 20);
    let chain = vec!["all"; 3000].join(" and ");
    assert_eq!(select(&s, &chain).len(), 20);
}

#[test]
fn random_token_strings_never_panic() {
    // A deterministic generator: xorshift over a vocabulary of keywords, values and stray
    // punctuation, so that every failure reproduces.
    let vocabulary = [
        "and", "or", "not", "(", ")", "within", "exwithin", "of", "same", "as", "residue", "chain", "name", "resid",
        "to", "index", "x", "<", ">=", "==", "!=", "!", "5", "-3", "1e9", "nan", "inf", "10:20", "A:42", "CA", "\"C.*",
        "\"[\"", "C*", "[", "'", "protein", "water", "helix", "60B", "mass", "beta", "=", "0.5", "", "ΔΩ",
    ];
    let s = toy();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let start = std::time::Instant::now();
    for _ in 0..20_000 {
        let mut text = String::new();
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        for _ in 0..(state % 12) {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            text.push_str(vocabulary[(state % vocabulary.len() as u64) as usize]);
            text.push(if state & 256 == 0 { ' ' } else { '\t' });
        }
        if let Ok(selection) = text.parse::<Selection>() {
            let _ = selection.evaluate(&s);
        }
    }
    assert!(start.elapsed().as_secs() < 20, "bounded time");
}

#[test]
fn within_equals_a_brute_force_over_scattered_atoms() {
    let mut b = StructureBuilder::default();
    let mut state = 0x9e37_79b9u32;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        (state % 10_000) as f32 / 10_000.0
    };
    for r in 0..400 {
        b.begin_residue(ShortName::new("ALA"), r, None);
        for _ in 0..5 {
            let p = Vec3::new(next() * 40.0, next() * 30.0, next() * 20.0);
            b.push_atom(ShortName::new("C"), Element::C, p, 0.0, false);
        }
    }
    let s = b.finish(1);
    for (distance, of) in [(5.0f32, "resid 7"), (3.0, "index 0 to 99"), (0.7, "x < 10"), (12.0, "resid 390 to 399")] {
        let seeds: Vec<u32> = select(&s, of);
        let expected: Vec<u32> = (0..s.atoms.len() as u32)
            .filter(|&i| {
                seeds.iter().any(|&j| s.atoms[i as usize].position.distance(s.atoms[j as usize].position) <= distance)
            })
            .collect();
        assert_eq!(select(&s, &format!("within {distance} of {of}")), expected, "within {distance} of {of}");
    }
}
