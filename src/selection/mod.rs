//! Residue selections as users type them (`A:42`, `A:40-50`, `42`, `resname HEM`, `chain B`,
//! `segid PROA`), resolved against a structure, and the centroid that autofocus puts the focal
//! plane on. Plain Rust.
//!
//! A chain prefix (`A:42`) names a chain identifier, or a segment in files whose chains have
//! none (CHARMM and NAMD files: `PROA:42`), so that every residue has a name that selects it.

use crate::structure::{Chain, Residue, Structure};
use glam::Vec3;

/// A set of residues.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Residues numbered `first..=last`, optionally one insertion code, in one chain or in any
    /// chain (many MD files have no chain identifiers).
    Residues {
        /// The chain id (None: any chain).
        chain: Option<String>,
        /// The first residue number.
        first: i32,
        /// The last residue number.
        last: i32,
        /// The insertion code, for a single residue.
        insertion_code: Option<char>,
    },
    /// Every residue with this name (`resname HEM`).
    ResidueName(String),
    /// Every residue of this chain (`chain B`).
    Chain(String),
    /// VMD's `segid`: PDB columns 73-76.
    Segment(String),
}

/// Why a selection cannot be used.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum SelectionError {
    #[error(
        "cannot read selection {0:?}: use A:42, A:40-50, A:42B (insertion code), 42, 40-50, resname HEM, chain B or segid PROA"
    )]
    /// The text does not read as a selection.
    Syntax(String),
    #[error("{0}")]
    /// It reads, but selects no residue of the structure.
    NotFound(String),
}

fn parse_number_and_code(s: &str) -> Option<(i32, Option<char>)> {
    let s = s.trim();
    let split = s.find(|c: char| c.is_ascii_alphabetic()).filter(|&i| i > 0).unwrap_or(s.len());
    let number = s[..split].parse().ok()?;
    let code = s[split..].chars().next();
    (s[split..].chars().count() <= 1).then_some((number, code))
}

impl std::str::FromStr for Selection {
    type Err = SelectionError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let t = text.trim();
        let syntax = || SelectionError::Syntax(text.to_string());
        let mut words = t.split_whitespace();
        match (words.next(), words.next(), words.next()) {
            (Some(k), Some(name), None) if k.eq_ignore_ascii_case("resname") => {
                return Ok(Selection::ResidueName(name.to_ascii_uppercase()));
            }
            (Some(k), Some(id), None) if k.eq_ignore_ascii_case("chain") => {
                return Ok(Selection::Chain(id.to_string()));
            }
            (Some(k), Some(id), None) if k.eq_ignore_ascii_case("segid") => {
                return Ok(Selection::Segment(id.to_string()));
            }
            (Some(_), None, None) => {}
            _ => return Err(syntax()),
        }
        let (chain, numbers) = match t.split_once(':') {
            Some((chain, rest)) if !chain.is_empty() => (Some(chain.to_string()), rest),
            Some(_) => return Err(syntax()),
            None => (None, t),
        };
        // A minus after the first character separates a range (the first number may be negative).
        let (first, last) = match numbers.get(1..).and_then(|r| r.find('-')).map(|i| i + 1) {
            Some(i) => {
                let (a, _) = parse_number_and_code(&numbers[..i]).filter(|(_, c)| c.is_none()).ok_or_else(syntax)?;
                let (b, _) =
                    parse_number_and_code(&numbers[i + 1..]).filter(|(_, c)| c.is_none()).ok_or_else(syntax)?;
                ((a, None), b)
            }
            None => {
                let (n, code) = parse_number_and_code(numbers).ok_or_else(syntax)?;
                ((n, code), n)
            }
        };
        let ((first, insertion_code), last) = (first, last);
        if last < first {
            return Err(syntax());
        }
        Ok(Selection::Residues { chain, first, last, insertion_code })
    }
}

impl std::fmt::Display for Selection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Selection::Residues { chain, first, last, insertion_code } => {
                if let Some(chain) = chain {
                    write!(f, "{chain}:")?;
                }
                write!(f, "{first}")?;
                if let Some(code) = insertion_code {
                    write!(f, "{code}")?;
                }
                if last != first {
                    write!(f, "-{last}")?;
                }
                Ok(())
            }
            Selection::ResidueName(name) => write!(f, "resname {name}"),
            Selection::Chain(id) => write!(f, "chain {id}"),
            Selection::Segment(id) => write!(f, "segid {id}"),
        }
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
    /// The selection that names exactly this residue (by chain, number and insertion code).
    pub fn of_residue(structure: &Structure, residue: &Residue) -> Selection {
        let chain = chain_name(structure.chain_of(residue));
        Selection::Residues {
            chain: (!chain.is_empty()).then(|| chain.to_string()),
            first: residue.number,
            last: residue.number,
            insertion_code: residue.insertion_code,
        }
    }

    fn matches(&self, structure: &Structure, residue: &Residue) -> bool {
        let chain_of = structure.chain_of(residue);
        match self {
            Selection::Residues { chain, first, last, insertion_code } => {
                chain.as_ref().is_none_or(|c| c == chain_name(chain_of))
                    && (*first..=*last).contains(&residue.number)
                    && (insertion_code.is_none() || residue.insertion_code == *insertion_code)
            }
            Selection::ResidueName(name) => residue.name.as_str().eq_ignore_ascii_case(name),
            Selection::Chain(id) => chain_of.id == *id,
            Selection::Segment(id) => chain_of.segment == *id,
        }
    }

    /// Indices of the selected residues, or an error that lists what exists nearby.
    pub fn residues(&self, structure: &Structure) -> Result<Vec<u32>, SelectionError> {
        let found: Vec<u32> = (0..structure.residues.len() as u32)
            .filter(|&i| self.matches(structure, &structure.residues[i as usize]))
            .collect();
        if !found.is_empty() {
            return Ok(found);
        }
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
        let nearby = match self {
            Selection::Residues { chain, first, .. } => {
                let mut candidates: Vec<&Residue> = structure
                    .residues
                    .iter()
                    .filter(|r| chain.as_ref().is_none_or(|c| c == chain_name(structure.chain_of(r))))
                    .collect();
                candidates.sort_by_key(|r| (r.number - first).abs());
                let near: Vec<String> = candidates.iter().take(5).map(|r| describe(structure, r)).collect();
                if near.is_empty() { String::new() } else { format!("; nearest: {}", near.join(", ")) }
            }
            _ => String::new(),
        };
        Err(SelectionError::NotFound(format!("no residue matches {self}; {chain_list}{nearby}")))
    }

    /// Centre of the selected atoms (unweighted), Å.
    pub fn centroid(&self, structure: &Structure) -> Result<Vec3, SelectionError> {
        let residues = self.residues(structure)?;
        let atoms = residues.iter().flat_map(|&r| {
            let range = &structure.residues[r as usize].atoms;
            structure.atoms[range.start as usize..range.end as usize].iter()
        });
        let (sum, n) = atoms.fold((Vec3::ZERO, 0usize), |(s, n), a| (s + a.position, n + 1));
        Ok(sum / n.max(1) as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residues(chain: Option<&str>, first: i32, last: i32, code: Option<char>) -> Selection {
        Selection::Residues { chain: chain.map(String::from), first, last, insertion_code: code }
    }

    #[test]
    fn parses_what_users_type() {
        assert_eq!("A:42".parse(), Ok(residues(Some("A"), 42, 42, None)));
        assert_eq!(" A:40-50 ".parse(), Ok(residues(Some("A"), 40, 50, None)));
        assert_eq!("H:60B".parse(), Ok(residues(Some("H"), 60, 60, Some('B'))));
        assert_eq!("42".parse(), Ok(residues(None, 42, 42, None)));
        assert_eq!("-3-5".parse(), Ok(residues(None, -3, 5, None)));
        assert_eq!("resname hem".parse(), Ok(Selection::ResidueName("HEM".into())));
        assert_eq!("chain B".parse(), Ok(Selection::Chain("B".into())));
        assert_eq!("segid PROA".parse(), Ok(Selection::Segment("PROA".into())));
        for bad in ["", "A:", ":42", "A:x", "50-40", "resname", "chain A B", "A:4-5C", "42BC", "hello world"] {
            assert!(bad.parse::<Selection>().is_err(), "{bad:?}");
        }
        assert_eq!("A:40-50".parse::<Selection>().unwrap().to_string(), "A:40-50");
    }

    #[test]
    fn a_residue_names_itself() {
        let mut b = crate::structure::StructureBuilder::default();
        for (chain, number, code) in [("A", 60, None), ("A", 60, Some('B')), ("", 7, None), ("", 7, None)] {
            b.begin_chain_in_segment(chain, if number == 7 && b.atom_count() == 3 { "SOLV" } else { "" });
            b.begin_residue(crate::structure::ShortName::new("GLY"), number, code);
            b.push_atom(crate::structure::ShortName::new("CA"), crate::structure::Element::C, Vec3::ZERO, 0.0, false);
        }
        let s = b.finish(1);
        let names: Vec<String> = s.residues.iter().map(|r| describe(&s, r)).collect();
        assert_eq!(names, ["A:60 GLY", "A:60B GLY", "7 GLY", "SOLV:7 GLY"]);
        for (i, r) in s.residues.iter().enumerate() {
            assert!(Selection::of_residue(&s, r).residues(&s).unwrap().contains(&(i as u32)));
        }
        assert_eq!(Selection::of_residue(&s, &s.residues[1]).residues(&s).unwrap(), [1]);
        assert_eq!(Selection::of_residue(&s, &s.residues[3]).residues(&s).unwrap(), [3]);
        assert_eq!(Selection::Segment("SOLV".into()).residues(&s).unwrap(), [3]);
    }
}
