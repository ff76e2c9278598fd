//! A label's text: free text with fields in braces, `{resname}{resid}` by default, as
//! ChimeraX's `label ... text` and PyMOL's `label` expressions name an atom's attributes.

use super::AnnotateError;
use crate::structure::Structure;
use std::fmt::Write;

/// What a field in braces stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// The residue name (`ASP`).
    Resname,
    /// The residue number, with its insertion code (`25`, `52A`).
    Resid,
    /// The chain identifier (empty where the file has none).
    Chain,
    /// The atom name (`CA`): a label per atom.
    Name,
    /// The atom's index in the file, from 0 as VMD's `index`: a label per atom.
    Index,
    /// The element symbol: a label per atom.
    Element,
}

impl Field {
    /// Every field, by the word written between the braces.
    pub const ALL: [(&'static str, Field); 6] = [
        ("resname", Field::Resname),
        ("resid", Field::Resid),
        ("chain", Field::Chain),
        ("name", Field::Name),
        ("index", Field::Index),
        ("element", Field::Element),
    ];

    /// Whether the field tells atoms of one residue apart.
    fn is_atomic(self) -> bool {
        matches!(self, Field::Name | Field::Index | Field::Element)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Part {
    Text(String),
    Field(Field),
}

/// A parsed label format.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelFormat {
    parts: Vec<Part>,
}

impl Default for LabelFormat {
    fn default() -> Self {
        Self::parse(LabelFormat::DEFAULT).expect("the default label format parses")
    }
}

impl LabelFormat {
    /// A residue's name and number, `ASP25`.
    pub const DEFAULT: &'static str = "{resname}{resid}";

    /// Reads a format; `{{` and `}}` are literal braces. An unknown or unclosed field is an
    /// error naming it and the fields there are.
    pub fn parse(text: &str) -> Result<Self, AnnotateError> {
        let mut parts = Vec::new();
        let mut literal = String::new();
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '{' if chars.peek() == Some(&'{') => {
                    chars.next();
                    literal.push('{');
                }
                '}' if chars.peek() == Some(&'}') => {
                    chars.next();
                    literal.push('}');
                }
                '{' => {
                    let word: String = chars.by_ref().take_while(|&c| c != '}').collect();
                    let field = Field::ALL.iter().find(|(name, _)| *name == word.trim()).map(|(_, f)| *f);
                    let field = field
                        .ok_or_else(|| AnnotateError::UnknownField { field: word.clone(), format: text.to_string() })?;
                    if !literal.is_empty() {
                        parts.push(Part::Text(std::mem::take(&mut literal)));
                    }
                    parts.push(Part::Field(field));
                }
                c => literal.push(c),
            }
        }
        if !literal.is_empty() {
            parts.push(Part::Text(literal));
        }
        Ok(Self { parts })
    }

    /// Whether it labels each atom (it names an atom's own field) rather than each residue.
    pub fn per_atom(&self) -> bool {
        self.parts.iter().any(|p| matches!(p, Part::Field(f) if f.is_atomic()))
    }

    /// The text for atom `atom` of `structure`.
    pub fn text(&self, structure: &Structure, atom: u32) -> String {
        let a = &structure.atoms[atom as usize];
        let residue = structure.residue_of(a);
        let mut out = String::new();
        for part in &self.parts {
            match part {
                Part::Text(t) => out.push_str(t),
                Part::Field(Field::Resname) => out.push_str(residue.name.as_str()),
                Part::Field(Field::Resid) => {
                    let _ = write!(out, "{}", residue.number);
                    out.extend(residue.insertion_code);
                }
                Part::Field(Field::Chain) => out.push_str(&structure.chains[residue.chain as usize].id),
                Part::Field(Field::Name) => out.push_str(a.name.as_str()),
                Part::Field(Field::Index) => {
                    let _ = write!(out, "{atom}");
                }
                Part::Field(Field::Element) => out.push_str(a.element.symbol()),
            }
        }
        out
    }
}
