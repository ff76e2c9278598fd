//! What the readers share: one atom record as the PDB and mmCIF readers cut it from a line or
//! a loop row, the assembler that groups records into residues and chains (one alternate
//! location per residue), the element cache that infers an element once per distinct name
//! (GRO's too), and the tally of lines skipped, reported as one warning per reason.

use super::{Element, ShortName, Structure, StructureBuilder, infer_element};
use glam::Vec3;
use std::collections::HashMap;

/// One atom as a file states it, borrowed from the file's text.
pub(super) struct AtomRecord<'a> {
    pub name: &'a str,
    /// The alternate location indicator; `None` for atoms with a single position.
    pub alt_loc: Option<u8>,
    pub residue_name: &'a str,
    pub residue_number: i32,
    pub insertion_code: Option<char>,
    pub chain: &'a str,
    /// PDB columns 73-76 (CHARMM and NAMD name molecules by segment, not chain).
    pub segment: &'a str,
    pub position: Vec3,
    pub b_factor: f32,
    /// 1 where the file gives none.
    pub occupancy: f32,
    /// The file's serial, where it numbers atoms.
    pub serial: Option<i32>,
    /// The element column when it names an element; inferred from the names otherwise.
    pub element: Option<Element>,
    pub hetero: bool,
}

/// Coordinates beyond this (Å) are garbage, not a molecule: PDB's own fields end at 9999.999.
pub(super) const MAX_COORDINATE: f32 = 1.0e6;

/// Why a coordinate triple is unusable, if it is.
pub(super) fn check_position(position: Vec3) -> Result<Vec3, &'static str> {
    if position.is_finite() && position.abs().max_element() < MAX_COORDINATE {
        Ok(position)
    } else {
        Err("coordinates out of range")
    }
}

#[derive(PartialEq)]
struct ResidueKey {
    number: i32,
    insertion_code: Option<char>,
    name: ShortName<5>,
}

/// Groups atom records, in file order, into residues and chains.
pub(super) struct Assembler {
    builder: StructureBuilder,
    chain_ended: bool,
    residue: Option<ResidueKey>,
    /// The alternate location kept in the current residue: the first one it shows.
    kept_alt: Option<u8>,
    skipped_alt: Option<(usize, usize)>,
    elements: ElementCache,
}

/// Inferred elements by atom and residue name: MD files repeat a few dozen pairs, so a small
/// direct-mapped table answers nearly every atom, in front of a map with the standard
/// (flooding-resistant) hasher for the rest.
pub(super) struct ElementCache {
    recent: Box<[(u128, Element); 256]>,
    all: HashMap<u128, Element>,
}

impl ElementCache {
    pub fn new() -> Self {
        // Key 0 (two empty names) never occurs: records without an atom name are refused.
        Self { recent: Box::new([(0, Element::UNKNOWN); 256]), all: HashMap::new() }
    }

    pub fn get(&mut self, name: ShortName<4>, residue: ShortName<5>, infer: impl FnOnce() -> Element) -> Element {
        let mut key = [0u8; 16];
        key[..4].copy_from_slice(&name.bytes());
        key[4..9].copy_from_slice(&residue.bytes());
        let key = u128::from_le_bytes(key);
        let slot = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15_f39c_c060_5ced_c835) >> 120) as usize;
        if self.recent[slot].0 == key {
            return self.recent[slot].1;
        }
        let element = *self.all.entry(key).or_insert_with(infer);
        self.recent[slot] = (key, element);
        element
    }
}

impl Assembler {
    /// `expected_atoms` only sizes the first allocation; callers bound it by what the file's
    /// length can hold.
    pub fn new(expected_atoms: usize) -> Self {
        Self {
            builder: StructureBuilder::with_capacity(expected_atoms),
            chain_ended: false,
            residue: None,
            kept_alt: None,
            skipped_alt: None,
            elements: ElementCache::new(),
        }
    }

    /// Adds a record read on `line`; returns false if it was an alternate location that is
    /// not kept.
    pub fn push(&mut self, line: usize, atom: &AtomRecord) -> bool {
        // Lengths first: most files repeat one chain for thousands of atoms, and `==` on
        // strings calls `memcmp` even for the empty ones of MD files.
        let same = |a: &String, b: &str| a.len() == b.len() && (a.is_empty() || a == b);
        let same_chain = !self.chain_ended
            && self.builder.current_chain().is_some_and(|c| same(&c.id, atom.chain) && same(&c.segment, atom.segment));
        if !same_chain {
            self.builder.begin_chain_in_segment(atom.chain, atom.segment);
            self.chain_ended = false;
            self.residue = None;
        }
        let residue_name = ShortName::new(atom.residue_name);
        let key = ResidueKey { number: atom.residue_number, insertion_code: atom.insertion_code, name: residue_name };
        if self.residue.as_ref() != Some(&key) {
            self.builder.begin_residue(key.name, key.number, key.insertion_code);
            self.residue = Some(key);
            self.kept_alt = None;
        }
        if let Some(alt) = atom.alt_loc {
            match self.kept_alt {
                None => self.kept_alt = Some(alt),
                Some(kept) if kept == alt => {}
                Some(_) => {
                    self.skipped_alt.get_or_insert((line, 0)).1 += 1;
                    return false;
                }
            }
        }
        let name = ShortName::new(atom.name);
        let element = atom
            .element
            .unwrap_or_else(|| self.elements.get(name, residue_name, || infer_element(atom.name, atom.residue_name)));
        let pushed = self.builder.push_atom(name, element, atom.position, atom.b_factor, atom.hetero);
        pushed.occupancy = atom.occupancy;
        pushed.alt_loc = atom.alt_loc.map(char::from);
        if let Some(serial) = atom.serial {
            pushed.serial = serial;
        }
        true
    }

    /// A TER record: the next atom starts a new chain even if it names the same one.
    pub fn end_chain(&mut self) {
        self.chain_ended = true;
    }

    pub fn atom_count(&self) -> usize {
        self.builder.atom_count()
    }

    pub fn finish(self, model_count: usize, warnings: &mut Vec<String>) -> Structure {
        if let Some((first, count)) = self.skipped_alt {
            warnings.push(format!(
                "alternate locations: kept the first of each residue, skipped {count} atom(s) of the others (first on line {first})"
            ));
        }
        self.builder.finish(model_count)
    }
}

/// Lines a reader could not use, by reason: one warning each, with the first line and a count.
#[derive(Default)]
pub(super) struct Skipped {
    reasons: Vec<(&'static str, usize, usize)>,
}

impl Skipped {
    pub fn add(&mut self, line: usize, reason: &'static str) {
        match self.reasons.iter_mut().find(|(r, _, _)| *r == reason) {
            Some((_, _, count)) => *count += 1,
            None => self.reasons.push((reason, line, 1)),
        }
    }

    /// Each reason with the first line it was met on.
    pub fn reasons(&self) -> impl Iterator<Item = (&'static str, usize)> + '_ {
        self.reasons.iter().map(|&(reason, line, _)| (reason, line))
    }

    pub fn into_warnings(self, warnings: &mut Vec<String>) {
        for (reason, first, count) in self.reasons {
            warnings.push(if count == 1 {
                format!("line {first} skipped: {reason}")
            } else {
                format!("{count} lines skipped: {reason} (first on line {first})")
            });
        }
    }
}
