//! Secondary structure per residue, in plain Rust: the file's own records where it has them
//! (`structure::Structure::secondary`), DSSP's assignment otherwise or when asked for
//! (`dssp`).

pub mod dssp;

use crate::structure::{SecondaryStructure, Structure};

/// Where a structure's secondary structure comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum SecondarySource {
    /// The file's HELIX/SHEET records (mmCIF `_struct_conf`, `_struct_sheet_range`) where it
    /// has them, DSSP otherwise.
    #[default]
    File,
    /// DSSP, whatever the file says.
    Dssp,
}

/// Each residue's secondary structure (by residue index) and where it came from.
pub fn secondary_structure(
    structure: &Structure,
    source: SecondarySource,
) -> (Vec<SecondaryStructure>, SecondarySource) {
    match (&structure.secondary, source) {
        (Some(records), SecondarySource::File) => (records.clone(), SecondarySource::File),
        _ => (dssp::assign(structure), SecondarySource::Dssp),
    }
}

/// One letter a residue, DSSP's (`H G I E B T S`, `-` for coil).
pub fn letters(secondary: &[SecondaryStructure]) -> String {
    secondary.iter().map(|s| s.letter()).collect()
}
