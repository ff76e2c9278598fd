//! Atom selections in VMD's language (`protein and name CA`, `within 5 of resname ATP`, `same
//! residue as water and z > 10`), parsed once into an expression and evaluated to a set of
//! atoms; the residue shorthands users type (`A:42`, `A:40-50`, `42`, `PROA:42`) are words of
//! it. Plain Rust. `docs/selections.md` is the user's reference; `words.rs` defines each word.
//!
//! A chain prefix (`A:42`) names a chain identifier, or a segment in files whose chains have
//! none (CHARMM and NAMD files: `PROA:42`), so that every residue has a name that selects it.

mod display;
mod eval;
mod lexer;
mod parser;
mod pattern;
mod shorthand;
pub mod words;

pub use lexer::Comparison;
pub use parser::{Expr, MAX_DEPTH, MAX_TEXT, NumberValue};
pub use pattern::{Pattern, PatternKind};
pub use shorthand::Shorthand;

use crate::structure::{Chain, Residue, Structure};
use fixedbitset::FixedBitSet;
use glam::Vec3;

/// A parsed selection: the text as typed and the expression it reads as.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    text: String,
    expr: Expr,
}

/// Why a selection cannot be used.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum SelectionError {
    /// The text does not read as a selection; the message names the word and its column.
    #[error("selection {text:?}: {message}")]
    Syntax {
        /// The selection as typed.
        text: String,
        /// Where the problem is, 1-based, in characters.
        column: usize,
        /// What is wrong there.
        message: String,
    },
    /// It reads, but selects no atom of the structure.
    #[error("selection {text:?} selects no atom of this structure{hint}")]
    Empty {
        /// The selection as typed.
        text: String,
        /// What the structure has instead (chains, nearest residues), with a leading "; ".
        hint: String,
    },
}

impl SelectionError {
    pub(crate) fn syntax(text: &str, column: usize, message: String) -> Self {
        SelectionError::Syntax { text: text.to_string(), column, message }
    }

    /// The same error with `suffix` added to its message.
    pub(crate) fn with_suffix(mut self, suffix: &str) -> Self {
        if let SelectionError::Syntax { message, .. } = &mut self {
            message.push_str(suffix);
        }
        self
    }
}

/// A set of atoms, by structure index.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct AtomSet(FixedBitSet);

impl AtomSet {
    /// The atoms, in file order.
    pub fn indices(&self) -> impl Iterator<Item = u32> + '_ {
        self.0.ones().map(|i| i as u32)
    }

    /// How many atoms it holds.
    pub fn len(&self) -> usize {
        self.0.count_ones(..)
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.0.is_clear()
    }

    /// Whether it holds atom `index`.
    pub fn contains(&self, index: usize) -> bool {
        self.0.contains(index)
    }

    /// Centre of its atoms (unweighted), Å; NaN where it is empty.
    pub fn centroid(&self, structure: &Structure) -> Vec3 {
        let sum = self.indices().fold(Vec3::ZERO, |s, i| s + structure.atoms[i as usize].position);
        sum / self.len() as f32
    }

    /// The residues that hold at least one of its atoms, in file order.
    pub fn residues(&self, structure: &Structure) -> Vec<u32> {
        let mut residues: Vec<u32> = self.indices().map(|i| structure.atoms[i as usize].residue).collect();
        residues.dedup();
        residues
    }
}

impl std::str::FromStr for Selection {
    type Err = SelectionError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        Ok(Selection { expr: parser::parse(text)?, text: text.to_string() })
    }
}

/// A selection built rather than typed: its text is the expression's canonical one.
impl From<Expr> for Selection {
    fn from(expr: Expr) -> Self {
        Selection { text: expr.to_string(), expr }
    }
}

/// The text as typed.
impl std::fmt::Display for Selection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// What a chain prefix (`A:42`) names: the chain identifier, or the segment where there is none.
pub fn chain_name(chain: &Chain) -> &str {
    if chain.id.is_empty() { &chain.segment } else { &chain.id }
}

/// A chain as the panel and tooltips label it: `chain A`, `segid PROA`, both, or neither.
pub fn chain_label(chain: &Chain) -> String {
    match (chain.id.is_empty(), chain.segment.is_empty()) {
        (false, true) => format!("chain {}", chain.id),
        (true, false) => format!("segid {}", chain.segment),
        (false, false) => format!("chain {}, segid {}", chain.id, chain.segment),
        (true, true) => "no chain id".to_string(),
    }
}

/// A residue as users name it: `A:42 GLU`, or `42 GLU` without a chain identifier.
pub fn describe(structure: &Structure, residue: &Residue) -> String {
    format!("{} {}", Selection::of_residue(structure, residue), residue.name)
}

impl Selection {
    /// The parsed expression.
    pub fn expr(&self) -> &Expr {
        &self.expr
    }

    /// The selection that names exactly this residue (by chain, number and insertion code).
    pub fn of_residue(structure: &Structure, residue: &Residue) -> Selection {
        let chain = chain_name(structure.chain_of(residue));
        let shorthand = Shorthand {
            chain: (!chain.is_empty()).then(|| chain.to_string()),
            first: residue.number,
            last: residue.number,
            insertion_code: residue.insertion_code,
        };
        Selection::from(Expr::Residues(shorthand))
    }

    /// The atoms it selects, possibly none.
    pub fn evaluate(&self, structure: &Structure) -> AtomSet {
        eval::Evaluator::new(structure).evaluate(&self.expr)
    }

    /// The atoms it selects; selecting none is an error that says what the structure has.
    pub fn atoms(&self, structure: &Structure) -> Result<AtomSet, SelectionError> {
        let atoms = self.evaluate(structure);
        if atoms.is_empty() {
            return Err(SelectionError::Empty { text: self.text.clone(), hint: self.empty_hint(structure) });
        }
        Ok(atoms)
    }

    /// The residues that hold a selected atom, or the error of [`Selection::atoms`].
    pub fn residues(&self, structure: &Structure) -> Result<Vec<u32>, SelectionError> {
        Ok(self.atoms(structure)?.residues(structure))
    }

    /// Centre of the selected atoms (unweighted), Å.
    pub fn centroid(&self, structure: &Structure) -> Result<Vec3, SelectionError> {
        Ok(self.atoms(structure)?.centroid(structure))
    }

    /// For a residue shorthand that names nothing: the chains the file has, the residues
    /// nearest the number asked for.
    fn empty_hint(&self, structure: &Structure) -> String {
        let Expr::Residues(Shorthand { chain, first, .. }) = &self.expr else { return String::new() };
        let chains: Vec<&str> = structure.chains.iter().map(chain_name).collect();
        let no_ids = structure.chains.iter().all(|c| c.id.is_empty());
        let chain_list = if chains.iter().all(|c| c.is_empty()) {
            "the file has no chain identifiers (select by number alone, e.g. 42)".to_string()
        } else if no_ids {
            let mut segments: Vec<&str> = chains.iter().copied().filter(|c| !c.is_empty()).collect();
            segments.dedup();
            format!(
                "the file has no chain identifiers; its segments: {} (select {}:42 or segid {})",
                segments.join(", "),
                segments[0],
                segments[0]
            )
        } else {
            let mut ids: Vec<&str> = chains.iter().copied().filter(|c| !c.is_empty()).collect();
            ids.dedup();
            format!("chains: {}", ids.join(", "))
        };
        let mut candidates: Vec<&Residue> = structure
            .residues
            .iter()
            .filter(|r| chain.as_ref().is_none_or(|c| c == chain_name(structure.chain_of(r))))
            .collect();
        candidates.sort_by_key(|r| (r.number - first).abs());
        let near: Vec<String> = candidates.iter().take(5).map(|r| describe(structure, r)).collect();
        let nearby = if near.is_empty() { String::new() } else { format!("; nearest: {}", near.join(", ")) };
        format!("; {chain_list}{nearby}")
    }
}

#[cfg(test)]
mod tests;
