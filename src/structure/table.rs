//! A structure handed over as columns, one row an atom, as MDAnalysis and mdtraj hold one (the
//! Python package's `Scene.from_mdanalysis`): grouped into residues and chains by the same
//! assembler the file readers use, so that a Universe read from a file gives the structure
//! molfocus reads from it.

use super::records::{Assembler, AtomRecord, check_position};
use super::{Element, Structure};
use glam::Vec3;

/// One column a row an atom; the optional ones take the readers' defaults where absent.
#[derive(Clone, Debug, Default)]
pub struct AtomColumns {
    /// Atom names (`CA`).
    pub names: Vec<String>,
    /// Residue names (`ALA`).
    pub residue_names: Vec<String>,
    /// Residue numbers.
    pub residue_numbers: Vec<i32>,
    /// Insertion codes ("" for none).
    pub insertion_codes: Option<Vec<String>>,
    /// Chain ids ("" for none).
    pub chains: Option<Vec<String>>,
    /// Segment ids ("" for none).
    pub segments: Option<Vec<String>>,
    /// Element symbols ("" to infer one from the names, as the readers do without a column).
    pub elements: Option<Vec<String>>,
    /// Positions, Å.
    pub positions: Vec<Vec3>,
    /// B-factors (0 where absent).
    pub b_factors: Option<Vec<f32>>,
    /// Occupancies (1 where absent).
    pub occupancies: Option<Vec<f32>>,
    /// Serial numbers (from 1 where absent).
    pub serials: Option<Vec<i32>>,
    /// HETATM records (none where absent).
    pub hetero: Option<Vec<bool>>,
}

/// Why columns make no structure; each names the column and, where it can, the atom (from 0).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// No atoms.
    #[error("no atoms")]
    Empty,
    /// A column of another length than the names.
    #[error("{column} has {rows} entries for {atoms} atoms")]
    Length {
        /// The column.
        column: &'static str,
        /// Its length.
        rows: usize,
        /// The number of atom names.
        atoms: usize,
    },
    /// A value no file could hold.
    #[error("atom {atom}: {column} {value:?}: {reason}")]
    Value {
        /// The atom, from 0.
        atom: usize,
        /// The column.
        column: &'static str,
        /// The value as given.
        value: String,
        /// What is wrong with it.
        reason: &'static str,
    },
}

/// Entry `i` of an optional text column, "" where the column is absent.
fn text(column: &Option<Vec<String>>, i: usize) -> &str {
    column.as_ref().map_or("", |c| c[i].as_str())
}

impl AtomColumns {
    fn check_lengths(&self) -> Result<(), TableError> {
        let atoms = self.names.len();
        if atoms == 0 {
            return Err(TableError::Empty);
        }
        let lengths = [
            ("residue names", Some(self.residue_names.len())),
            ("residue numbers", Some(self.residue_numbers.len())),
            ("positions", Some(self.positions.len())),
            ("insertion codes", self.insertion_codes.as_ref().map(Vec::len)),
            ("chains", self.chains.as_ref().map(Vec::len)),
            ("segments", self.segments.as_ref().map(Vec::len)),
            ("elements", self.elements.as_ref().map(Vec::len)),
            ("b-factors", self.b_factors.as_ref().map(Vec::len)),
            ("occupancies", self.occupancies.as_ref().map(Vec::len)),
            ("serials", self.serials.as_ref().map(Vec::len)),
            ("hetero flags", self.hetero.as_ref().map(Vec::len)),
        ];
        match lengths.into_iter().find(|(_, rows)| rows.is_some_and(|r| r != atoms)) {
            Some((column, rows)) => Err(TableError::Length { column, rows: rows.unwrap_or(0), atoms }),
            None => Ok(()),
        }
    }

    /// The structure these columns describe: every atom kept, in order (alternate locations
    /// are the caller's to choose), residues where the residue number, insertion code or name
    /// changes, chains where the chain or segment id changes.
    pub fn structure(&self) -> Result<Structure, TableError> {
        self.check_lengths()?;
        let bad = |atom, column, value: &str, reason| TableError::Value { atom, column, value: value.into(), reason };
        let mut assembler = Assembler::new(self.names.len());
        for i in 0..self.names.len() {
            let name = self.names[i].trim();
            if name.is_empty() || name.len() > 4 {
                return Err(bad(i, "name", name, "atom names are 1 to 4 characters"));
            }
            let position = check_position(self.positions[i])
                .map_err(|r| bad(i, "position", &format!("{}", self.positions[i]), r))?;
            let element = match text(&self.elements, i).trim() {
                "" => None,
                symbol => {
                    Some(Element::from_symbol(symbol).ok_or_else(|| bad(i, "element", symbol, "no such element"))?)
                }
            };
            let insertion_code = text(&self.insertion_codes, i).trim().chars().next();
            let record = AtomRecord {
                name,
                alt_loc: None,
                residue_name: self.residue_names[i].trim(),
                residue_number: self.residue_numbers[i],
                insertion_code,
                chain: text(&self.chains, i).trim(),
                segment: text(&self.segments, i).trim(),
                position,
                b_factor: self.b_factors.as_ref().map_or(0.0, |b| b[i]),
                occupancy: self.occupancies.as_ref().map_or(1.0, |o| o[i]),
                serial: self.serials.as_ref().map(|s| s[i]),
                element,
                hetero: self.hetero.as_ref().is_some_and(|h| h[i]),
            };
            assembler.push(i + 1, &record);
        }
        Ok(assembler.finish(1, &mut Vec::new()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_residues() -> AtomColumns {
        AtomColumns {
            names: ["N", "CA", "N", "CA"].map(String::from).to_vec(),
            residue_names: ["ALA", "ALA", "GLY", "GLY"].map(String::from).to_vec(),
            residue_numbers: vec![1, 1, 2, 2],
            segments: Some(["A", "A", "B", "B"].map(String::from).to_vec()),
            positions: (0..4).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn columns_group_into_residues_and_chains_with_inferred_elements() {
        let structure = two_residues().structure().unwrap();
        assert_eq!(structure.atoms.len(), 4);
        assert_eq!(structure.residues.len(), 2);
        assert_eq!(structure.chains.len(), 2);
        assert_eq!(structure.atoms[1].element, Element::from_symbol("C").unwrap());
        assert_eq!(structure.atoms[0].element, Element::from_symbol("N").unwrap());
    }

    #[test]
    fn bad_columns_name_the_column_and_the_atom() {
        let mut short = two_residues();
        short.residue_numbers.pop();
        assert_eq!(short.structure().unwrap_err().to_string(), "residue numbers has 3 entries for 4 atoms");
        let mut nan = two_residues();
        nan.positions[2].y = f32::NAN;
        assert!(nan.structure().unwrap_err().to_string().starts_with("atom 2: position"));
        let mut element = two_residues();
        element.elements = Some(["N", "C", "Xq", "C"].map(String::from).to_vec());
        assert_eq!(element.structure().unwrap_err().to_string(), "atom 2: element \"Xq\": no such element");
        assert_eq!(AtomColumns::default().structure().unwrap_err(), TableError::Empty);
    }
}
