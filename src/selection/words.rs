//! The language's vocabulary: every keyword, field and single word, each defined once here
//! (and in `docs/selections.md`'s table), following VMD's definitions where VMD has one.

use crate::structure::{Atom, Residue, Structure};
use glam::Vec3;

/// A field that holds text, matched against words, globs or regular expressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextField {
    /// The atom name (`name CA`).
    Name,
    /// The residue name (`resname ALA`).
    ResidueName,
    /// The chain identifier (`chain A`).
    Chain,
    /// The segment identifier (`segid PROA`, also `segname`).
    Segment,
    /// The element symbol, matched in any case (`element Cl` = `element CL`).
    Element,
    /// The alternate location indicator (`altloc A`; atoms with one position have none: `""`).
    AltLoc,
}

/// A field that holds a number, matched against values, ranges or a comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NumberField {
    /// The file's residue number, optionally with an insertion code (`resid 60B`).
    ResidueNumber,
    /// The 0-based residue index in file order.
    ResidueIndex,
    /// The 0-based atom index in file order.
    Index,
    /// The file's atom serial.
    Serial,
    /// Coordinates, Å.
    X,
    /// Coordinates, Å.
    Y,
    /// Coordinates, Å.
    Z,
    /// The temperature factor, Å².
    Beta,
    /// The occupancy.
    Occupancy,
    /// The element's standard atomic weight, Da.
    Mass,
}

impl NumberField {
    /// Whether the field holds whole numbers (and so takes `10:20` ranges).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            NumberField::ResidueNumber | NumberField::ResidueIndex | NumberField::Index | NumberField::Serial
        )
    }

    /// The field's value for atom `index`.
    pub fn value(self, structure: &Structure, index: usize) -> f64 {
        let atom = &structure.atoms[index];
        match self {
            NumberField::ResidueNumber => structure.residue_of(atom).number as f64,
            NumberField::ResidueIndex => atom.residue as f64,
            NumberField::Index => index as f64,
            NumberField::Serial => atom.serial as f64,
            NumberField::X => atom.position.x as f64,
            NumberField::Y => atom.position.y as f64,
            NumberField::Z => atom.position.z as f64,
            NumberField::Beta => atom.b_factor as f64,
            NumberField::Occupancy => atom.occupancy as f64,
            NumberField::Mass => atom.element.mass() as f64,
        }
    }
}

/// A single word that selects by a definition rather than a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Word {
    /// Every atom.
    All,
    /// No atom.
    None,
    /// Residues with a protein backbone: atoms named N, CA, C and O (or a terminal oxygen).
    Protein,
    /// Residues with a nucleic sugar-phosphate backbone.
    Nucleic,
    /// N CA C O of protein residues; the phosphate and sugar backbone of nucleic ones.
    Backbone,
    /// Protein atoms that are not backbone.
    Sidechain,
    /// Residues named as water (VMD's list and more).
    Water,
    /// Residues named as a monatomic ion.
    Ion,
    /// Neither protein nor nucleic (VMD's `hetero`).
    Hetero,
    /// Hetero residues that are neither water nor ion.
    Ligand,
    /// Element H, or, where the file gave no element, a name matching `[0-9]?H.*`.
    Hydrogen,
    /// Not hydrogen.
    NoHydrogen,
    /// Residues in a helix (alpha, 3-10 or pi).
    Helix,
    /// Residues in a beta strand or bridge.
    Sheet,
    /// Protein residues in neither a helix nor a strand.
    Coil,
}

/// What `same KEY as SEL` compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SameKey {
    /// The residue itself (`same residue as`).
    Residue,
    /// The residue number (`same resid as`: across chains, as in VMD).
    ResidueNumber,
    /// A text field (`same chain as`, `same segid as`, `same resname as`, ...).
    Text(TextField),
}

/// What a reserved word of the language is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keyword {
    /// `and`
    And,
    /// `or`
    Or,
    /// `not`
    Not,
    /// `of` (after `within D`)
    Of,
    /// `as` (after `same KEY`)
    As,
    /// `to` (in ranges)
    To,
    /// `within`
    Within,
    /// `exwithin`
    ExWithin,
    /// `same`
    Same,
    /// A single word.
    Word(Word),
    /// A text field.
    Text(TextField),
    /// A numeric field.
    Number(NumberField),
}

/// Every reserved word, as VMD spells it (lower case; values are matched case-sensitively, so
/// a residue named `ION` is never taken for the word `ion`).
pub const KEYWORDS: &[(&str, Keyword)] = &[
    ("and", Keyword::And),
    ("or", Keyword::Or),
    ("not", Keyword::Not),
    ("of", Keyword::Of),
    ("as", Keyword::As),
    ("to", Keyword::To),
    ("within", Keyword::Within),
    ("exwithin", Keyword::ExWithin),
    ("same", Keyword::Same),
    ("all", Keyword::Word(Word::All)),
    ("none", Keyword::Word(Word::None)),
    ("protein", Keyword::Word(Word::Protein)),
    ("nucleic", Keyword::Word(Word::Nucleic)),
    ("backbone", Keyword::Word(Word::Backbone)),
    ("sidechain", Keyword::Word(Word::Sidechain)),
    ("water", Keyword::Word(Word::Water)),
    ("waters", Keyword::Word(Word::Water)),
    ("ion", Keyword::Word(Word::Ion)),
    ("hetero", Keyword::Word(Word::Hetero)),
    ("ligand", Keyword::Word(Word::Ligand)),
    ("hydrogen", Keyword::Word(Word::Hydrogen)),
    ("noh", Keyword::Word(Word::NoHydrogen)),
    ("helix", Keyword::Word(Word::Helix)),
    ("sheet", Keyword::Word(Word::Sheet)),
    ("betasheet", Keyword::Word(Word::Sheet)),
    ("coil", Keyword::Word(Word::Coil)),
    ("name", Keyword::Text(TextField::Name)),
    ("resname", Keyword::Text(TextField::ResidueName)),
    ("chain", Keyword::Text(TextField::Chain)),
    ("segid", Keyword::Text(TextField::Segment)),
    ("segname", Keyword::Text(TextField::Segment)),
    ("element", Keyword::Text(TextField::Element)),
    ("altloc", Keyword::Text(TextField::AltLoc)),
    ("resid", Keyword::Number(NumberField::ResidueNumber)),
    ("residue", Keyword::Number(NumberField::ResidueIndex)),
    ("index", Keyword::Number(NumberField::Index)),
    ("serial", Keyword::Number(NumberField::Serial)),
    ("x", Keyword::Number(NumberField::X)),
    ("y", Keyword::Number(NumberField::Y)),
    ("z", Keyword::Number(NumberField::Z)),
    ("beta", Keyword::Number(NumberField::Beta)),
    ("occupancy", Keyword::Number(NumberField::Occupancy)),
    ("mass", Keyword::Number(NumberField::Mass)),
];

/// The reserved word `text` is, if it is one.
pub fn keyword(text: &str) -> Option<Keyword> {
    KEYWORDS.iter().find(|(name, _)| *name == text).map(|&(_, k)| k)
}

/// The spelling of a keyword (the first one the table gives it).
pub fn spelling(keyword: Keyword) -> &'static str {
    KEYWORDS.iter().find(|(_, k)| *k == keyword).map_or("?", |&(name, _)| name)
}

/// The reserved word closest to a misspelt one, if one is close (VMD has no such hint; users
/// of every other tool expect it).
pub fn suggestion(text: &str) -> Option<&'static str> {
    let lower = text.to_ascii_lowercase();
    KEYWORDS
        .iter()
        .map(|&(name, _)| (strsim::damerau_levenshtein(&lower, name), name))
        // Two- and one-letter words (or, of, x) would be suggested for any short typo.
        .filter(|&(distance, name)| name.len() >= 3 && distance <= if name.len() <= 4 { 1 } else { 2 })
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, name)| name)
}

/// Water residue names: VMD's `water` macro (H2O HHO OHH HOH OH2 SOL WAT TIP TIP2 TIP3 TIP4)
/// with the other common water models' names (TIP5, SPC, SPCE, T3P, T4P, T5P, HOH's D2O).
pub const WATER_NAMES: &[&str] = &[
    "H2O", "HHO", "OHH", "HOH", "OH2", "SOL", "WAT", "TIP", "TIP2", "TIP3", "TIP4", "TIP5", "SPC", "SPCE", "T3P",
    "T4P", "T5P", "D2O", "DOD",
];

/// The atoms neither in water nor ions, by which a structure is oriented and framed (every atom
/// where there is nothing else: a water box), by structure index.
pub fn solute_atoms(structure: &Structure) -> Vec<u32> {
    let wet = |r: &Residue| WATER_NAMES.contains(&r.name.as_str()) || ION_NAMES.contains(&r.name.as_str());
    let solute: Vec<u32> = structure.residues.iter().filter(|r| !wet(r)).flat_map(|r| r.atoms.clone()).collect();
    if solute.is_empty() { (0..structure.atoms.len() as u32).collect() } else { solute }
}

/// The positions of [`solute_atoms`], as the structure has them.
pub fn solute_positions(structure: &Structure) -> Vec<Vec3> {
    solute_atoms(structure).into_iter().map(|i| structure.atoms[i as usize].position).collect()
}

/// Monatomic ion residue names: VMD's `ion` macro (AL BA CA CAL CD CES CLA CL CO CS CU CU1 CUA
/// HG IN IOD K MG MN3 MO3 MO4 MO5 MO6 NA NAW OC7 PB POT PT RB SOD TB TL WO4 YB ZN ZN1 ZN2), with
/// the PDB's and the AMBER and GROMACS force fields' other names for the same ions.
pub const ION_NAMES: &[&str] = &[
    "AL", "BA", "CA", "CAL", "CD", "CES", "CLA", "CL", "CO", "CS", "CU", "CU1", "CUA", "HG", "IN", "IOD", "K", "MG",
    "MN3", "MO3", "MO4", "MO5", "MO6", "NA", "NAW", "OC7", "PB", "POT", "PT", "RB", "SOD", "TB", "TL", "WO4", "YB",
    "ZN", "ZN1", "ZN2", "LI", "F", "BR", "I", "MN", "FE", "FE2", "NI", "SR", "NA+", "CL-", "K+", "LI+", "MG2", "CA2",
    "ZN2+", "Na+", "Cl-", "Li+", "Mg2+", "Ca2+", "Zn2+",
];

/// Atom names a protein residue's carbonyl (or terminal carboxyl) oxygen goes by.
const PROTEIN_OXYGENS: &[&str] = &["O", "OT1", "OT2", "OXT", "O1", "O2", "OC1", "OC2"];

/// Protein backbone atom names (VMD's and MDAnalysis's `backbone`).
const PROTEIN_BACKBONE: &[&str] = &["N", "CA", "C", "O"];

/// Nucleic backbone atom names (VMD's), primes written `'` or `*`.
const NUCLEIC_BACKBONE: &[&str] =
    &["P", "O1P", "O2P", "OP1", "OP2", "O3'", "C3'", "C4'", "C5'", "O5'", "O3*", "C3*", "C4*", "C5*", "O5*"];

/// The sugar atoms every nucleotide has, terminal ones included, one name per position.
const NUCLEIC_SUGAR: [[&str; 2]; 4] = [["C3'", "C3*"], ["C4'", "C4*"], ["C5'", "C5*"], ["O3'", "O3*"]];

fn names<'a>(structure: &'a Structure, residue: &Residue) -> impl Iterator<Item = &'a str> + 'a {
    structure.atoms[residue.atoms.start as usize..residue.atoms.end as usize].iter().map(|a| a.name.as_str())
}

/// VMD's protein rule: the residue has the backbone atoms N, CA, C and an oxygen, whatever it is
/// called, so modified and unknown residues (MSE, CSO, UNK) count.
pub fn is_protein(structure: &Structure, residue: &Residue) -> bool {
    let mut found = [false; 4];
    for name in names(structure, residue) {
        match name {
            "N" => found[0] = true,
            "CA" => found[1] = true,
            "C" => found[2] = true,
            o if PROTEIN_OXYGENS.contains(&o) => found[3] = true,
            _ => {}
        }
    }
    found.iter().all(|&f| f)
}

/// The nucleic rule: the residue has the sugar's C3', C4', C5' and O3' (`'` or `*`).
pub fn is_nucleic(structure: &Structure, residue: &Residue) -> bool {
    let mut found = [false; 4];
    for name in names(structure, residue) {
        if let Some(k) = NUCLEIC_SUGAR.iter().position(|pair| pair.contains(&name)) {
            found[k] = true;
        }
    }
    found.iter().all(|&f| f)
}

/// Whether the atom is backbone, given its residue's class.
pub fn is_backbone(atom: &Atom, protein: bool, nucleic: bool) -> bool {
    let name = atom.name.as_str();
    (protein && PROTEIN_BACKBONE.contains(&name)) || (nucleic && NUCLEIC_BACKBONE.contains(&name))
}

/// `hydrogen`: the element where the file (or the reader's inference) gave one, VMD's name rule
/// `[0-9]?H.*` where it is unknown.
pub fn is_hydrogen(atom: &Atom) -> bool {
    if atom.element != crate::structure::Element::UNKNOWN {
        return atom.element == crate::structure::Element::H;
    }
    let name = atom.name.as_str().as_bytes();
    let rest = if name.first().is_some_and(u8::is_ascii_digit) { &name[1..] } else { name };
    rest.first() == Some(&b'H')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_reads_back_and_misspellings_find_their_word() {
        for &(name, keyword) in KEYWORDS {
            assert_eq!(super::keyword(name), Some(keyword));
            assert_eq!(super::keyword(spelling(keyword)), Some(keyword));
        }
        assert_eq!(suggestion("protien"), Some("protein"));
        assert_eq!(suggestion("resnam"), Some("resname"));
        assert_eq!(suggestion("Water"), Some("water"));
        assert_eq!(suggestion("xyzzy"), None);
    }
}
