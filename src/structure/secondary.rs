//! Secondary structure per residue, in DSSP's eight letters (Kabsch & Sander 1983): from the
//! file's `HELIX`/`SHEET` records or `_struct_conf`/`_struct_sheet_range` where it has them.

/// One residue's secondary structure, as DSSP names it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SecondaryStructure {
    /// `H`: alpha helix.
    AlphaHelix,
    /// `G`: 3-10 helix.
    Helix310,
    /// `I`: pi helix.
    PiHelix,
    /// `E`: strand in a ladder.
    Strand,
    /// `B`: isolated beta bridge.
    Bridge,
    /// `T`: hydrogen-bonded turn.
    Turn,
    /// `S`: bend.
    Bend,
    /// `-`: none of these.
    #[default]
    Coil,
}

impl SecondaryStructure {
    /// DSSP's letter (`-` for coil).
    pub fn letter(self) -> char {
        match self {
            SecondaryStructure::AlphaHelix => 'H',
            SecondaryStructure::Helix310 => 'G',
            SecondaryStructure::PiHelix => 'I',
            SecondaryStructure::Strand => 'E',
            SecondaryStructure::Bridge => 'B',
            SecondaryStructure::Turn => 'T',
            SecondaryStructure::Bend => 'S',
            SecondaryStructure::Coil => '-',
        }
    }

    /// Any of the three helices.
    pub fn is_helix(self) -> bool {
        matches!(self, SecondaryStructure::AlphaHelix | SecondaryStructure::Helix310 | SecondaryStructure::PiHelix)
    }

    /// A strand or a bridge (VMD's `sheet`).
    pub fn is_strand(self) -> bool {
        matches!(self, SecondaryStructure::Strand | SecondaryStructure::Bridge)
    }
}

/// A run of residues that a file's `HELIX`/`SHEET` record (or mmCIF row) gives one secondary
/// structure, by chain identifier and residue number with insertion code.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SecondaryRecord {
    /// Where the record is, for the warning if it names residues the file lacks.
    pub line: usize,
    pub kind: SecondaryStructure,
    pub chain: String,
    pub first: (i32, Option<char>),
    pub last: (i32, Option<char>),
}

/// PDB's helix classes (HELIX columns 39-40): 1 right-handed alpha, 3 pi, 5 3-10; the rare
/// others are drawn as alpha helices.
pub(super) fn helix_class(class: i32) -> SecondaryStructure {
    match class {
        3 => SecondaryStructure::PiHelix,
        5 => SecondaryStructure::Helix310,
        _ => SecondaryStructure::AlphaHelix,
    }
}

/// Each residue's secondary structure from the records, None where there are none. A record
/// whose first or last residue the file lacks is left out, with one warning naming the lines.
pub(super) fn assign(
    structure: &super::Structure,
    records: &[SecondaryRecord],
    warnings: &mut Vec<String>,
) -> Option<Vec<SecondaryStructure>> {
    if records.is_empty() {
        return None;
    }
    let mut secondary = vec![SecondaryStructure::Coil; structure.residues.len()];
    let mut ignored = Vec::new();
    for record in records {
        let key = |r: &super::Residue| (r.number, r.insertion_code);
        let in_chain = |r: &&super::Residue| structure.chain_of(r).id == record.chain;
        let start = structure.residues.iter().position(|r| in_chain(&r) && key(r) == record.first);
        let run = start.and_then(|start| {
            let chain = structure.residues[start].chain;
            let length = structure.residues[start..]
                .iter()
                .take_while(|r| r.chain == chain)
                .position(|r| key(r) == record.last)?;
            Some(start..=start + length)
        });
        match run {
            Some(run) => secondary[run].fill(record.kind),
            None => ignored.push(record.line.to_string()),
        }
    }
    if !ignored.is_empty() {
        warnings.push(format!(
            "{} secondary-structure record(s) name residues the file lacks and were ignored (line {})",
            ignored.len(),
            ignored.join(", ")
        ));
    }
    Some(secondary)
}
