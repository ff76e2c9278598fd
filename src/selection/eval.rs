//! Evaluates an [`Expr`] over a structure into the set of atoms it selects, in time linear in
//! the atoms for every operator; `within` uses the shared spatial grid.

use super::parser::{Expr, NumberValue};
use super::pattern::Pattern;
use super::shorthand::Shorthand;
use super::words::{self, NumberField, SameKey, TextField, Word};
use super::{AtomSet, chain_name};
use crate::secondary::{SecondarySource, secondary_structure};
use crate::spatial::Grid;
use crate::structure::{SecondaryStructure, Structure};
use fixedbitset::FixedBitSet;
use glam::{Vec3, Vec4};
use std::collections::HashSet;
use std::ops::ControlFlow;

/// Per-residue classes, worked out once per evaluation when a word needs them.
struct Classes {
    protein: Vec<bool>,
    nucleic: Vec<bool>,
}

/// The residue classes, worked out on first use.
fn classes<'a>(structure: &Structure, cached: &'a mut Option<Classes>) -> &'a Classes {
    cached.get_or_insert_with(|| Classes {
        protein: structure.residues.iter().map(|r| words::is_protein(structure, r)).collect(),
        nucleic: structure.residues.iter().map(|r| words::is_nucleic(structure, r)).collect(),
    })
}

/// The secondary structure the words `helix`, `sheet` and `coil` read: the file's, or DSSP's
/// where the file has none, worked out once per evaluation.
fn secondary<'a>(structure: &Structure, cached: &'a mut Option<Vec<SecondaryStructure>>) -> &'a [SecondaryStructure] {
    cached.get_or_insert_with(|| secondary_structure(structure, SecondarySource::File).0)
}

/// Atoms of the residues for which `keep(residue index)` holds.
fn by_residue(structure: &Structure, mut keep: impl FnMut(usize) -> bool) -> FixedBitSet {
    let mut set = FixedBitSet::with_capacity(structure.atoms.len());
    for (i, residue) in structure.residues.iter().enumerate() {
        if keep(i) {
            set.insert_range(residue.atoms.start as usize..residue.atoms.end as usize);
        }
    }
    set
}

/// Atoms for which `keep(atom index)` holds.
fn by_atom(structure: &Structure, keep: impl Fn(usize) -> bool) -> FixedBitSet {
    let mut set = FixedBitSet::with_capacity(structure.atoms.len());
    for i in (0..structure.atoms.len()).filter(|&i| keep(i)) {
        set.insert(i);
    }
    set
}

pub(super) struct Evaluator<'a> {
    structure: &'a Structure,
    classes: Option<Classes>,
    secondary: Option<Vec<SecondaryStructure>>,
}

impl<'a> Evaluator<'a> {
    pub fn new(structure: &'a Structure) -> Self {
        Self { structure, classes: None, secondary: None }
    }

    fn n(&self) -> usize {
        self.structure.atoms.len()
    }

    fn classes(&mut self) -> &Classes {
        classes(self.structure, &mut self.classes)
    }

    pub fn evaluate(&mut self, expr: &Expr) -> AtomSet {
        AtomSet(self.set(expr))
    }

    fn set(&mut self, expr: &Expr) -> FixedBitSet {
        match expr {
            Expr::Word(word) => self.word(*word),
            Expr::Text(field, patterns) => self.text(*field, patterns),
            Expr::Number(field, values) => self.numbers(*field, values),
            Expr::Compare(field, op, value) => {
                let s = self.structure;
                by_atom(s, |i| op.holds(field.value(s, i), *value))
            }
            Expr::Residues(shorthand) => self.shorthand(shorthand),
            Expr::Not(inner) => {
                let mut set = self.set(inner);
                set.toggle_range(..);
                set
            }
            Expr::And(terms) => {
                let mut set = self.set(&terms[0]);
                for term in &terms[1..] {
                    if set.is_clear() {
                        break;
                    }
                    set.intersect_with(&self.set(term));
                }
                set
            }
            Expr::Or(terms) => {
                let mut set = self.set(&terms[0]);
                for term in &terms[1..] {
                    set.union_with(&self.set(term));
                }
                set
            }
            Expr::Within { distance, exclusive, of } => {
                let of = self.set(of);
                self.within(&of, *distance as f32, *exclusive)
            }
            Expr::Same(key, of) => {
                let of = self.set(of);
                self.same(*key, &of)
            }
        }
    }

    fn word(&mut self, word: Word) -> FixedBitSet {
        let s = self.structure;
        let n = self.n();
        match word {
            Word::All => {
                let mut set = FixedBitSet::with_capacity(n);
                set.insert_range(..);
                set
            }
            Word::None => FixedBitSet::with_capacity(n),
            Word::Protein => {
                let classes = self.classes();
                by_residue(s, |r| classes.protein[r])
            }
            Word::Nucleic => {
                let classes = self.classes();
                by_residue(s, |r| classes.nucleic[r])
            }
            Word::Backbone | Word::Sidechain => {
                let Classes { protein, nucleic } = self.classes();
                by_atom(s, |i| {
                    let atom = &s.atoms[i];
                    let r = atom.residue as usize;
                    let backbone = words::is_backbone(atom, protein[r], nucleic[r]);
                    if word == Word::Backbone { backbone } else { protein[r] && !backbone }
                })
            }
            Word::Water => by_residue(s, |r| words::WATER_NAMES.contains(&s.residues[r].name.as_str())),
            Word::Ion => by_residue(s, |r| words::ION_NAMES.contains(&s.residues[r].name.as_str())),
            Word::Hetero | Word::Ligand => {
                let Classes { protein, nucleic } = self.classes();
                by_residue(s, |r| {
                    let name = s.residues[r].name.as_str();
                    let hetero = !protein[r] && !nucleic[r];
                    hetero
                        && (word == Word::Hetero
                            || !(words::WATER_NAMES.contains(&name) || words::ION_NAMES.contains(&name)))
                })
            }
            Word::Hydrogen => by_atom(s, |i| words::is_hydrogen(&s.atoms[i])),
            Word::NoHydrogen => by_atom(s, |i| !words::is_hydrogen(&s.atoms[i])),
            Word::Helix | Word::Sheet | Word::Coil => {
                let secondary = secondary(s, &mut self.secondary);
                let protein = &classes(s, &mut self.classes).protein;
                by_residue(s, |r| match word {
                    Word::Helix => secondary[r].is_helix(),
                    Word::Sheet => secondary[r].is_strand(),
                    _ => protein[r] && !secondary[r].is_helix() && !secondary[r].is_strand(),
                })
            }
        }
    }

    fn text(&self, field: TextField, patterns: &[Pattern]) -> FixedBitSet {
        let s = self.structure;
        let any = |value: &str| patterns.iter().any(|p| p.matches(value));
        match field {
            TextField::Name => by_atom(s, |i| any(s.atoms[i].name.as_str())),
            TextField::Element => by_atom(s, |i| any(&s.atoms[i].element.symbol().to_ascii_uppercase())),
            TextField::AltLoc => {
                let empty = any("");
                by_atom(s, |i| match s.atoms[i].alt_loc {
                    Some(c) => any(c.encode_utf8(&mut [0u8; 4])),
                    None => empty,
                })
            }
            TextField::ResidueName => by_residue(s, |r| any(s.residues[r].name.as_str())),
            TextField::Chain => by_residue(s, |r| any(&s.chain_of(&s.residues[r]).id)),
            TextField::Segment => by_residue(s, |r| any(&s.chain_of(&s.residues[r]).segment)),
        }
    }

    fn numbers(&self, field: NumberField, values: &[NumberValue]) -> FixedBitSet {
        let s = self.structure;
        // Sorted, merged intervals, so that a list of thousands of values costs a binary search.
        let mut intervals: Vec<(f64, f64)> =
            values.iter().filter(|v| v.insertion_code.is_none()).map(|v| (v.lo, v.hi)).collect();
        intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(intervals.len());
        for (lo, hi) in intervals {
            match merged.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => merged.push((lo, hi)),
            }
        }
        let coded: Vec<(i32, char)> =
            values.iter().filter_map(|v| v.insertion_code.map(|c| (v.lo as i32, c))).collect();
        let in_intervals = |v: f64| {
            let k = merged.partition_point(|&(lo, _)| lo <= v);
            k > 0 && v <= merged[k - 1].1
        };
        match field {
            NumberField::ResidueNumber => by_residue(s, |r| {
                let residue = &s.residues[r];
                in_intervals(residue.number as f64)
                    || residue.insertion_code.is_some_and(|c| coded.contains(&(residue.number, c)))
            }),
            NumberField::ResidueIndex => by_residue(s, |r| in_intervals(r as f64)),
            NumberField::Index => {
                let mut set = FixedBitSet::with_capacity(self.n());
                for &(lo, hi) in &merged {
                    let (lo, hi) = (lo.max(0.0).ceil(), hi.min(self.n() as f64 - 1.0).floor());
                    if lo <= hi {
                        set.insert_range(lo as usize..hi as usize + 1);
                    }
                }
                set
            }
            field => by_atom(s, |i| in_intervals(field.value(s, i))),
        }
    }

    fn shorthand(&self, shorthand: &Shorthand) -> FixedBitSet {
        let s = self.structure;
        by_residue(s, |r| {
            let residue = &s.residues[r];
            shorthand.chain.as_ref().is_none_or(|c| c == chain_name(s.chain_of(residue)))
                && (shorthand.first..=shorthand.last).contains(&residue.number)
                && (shorthand.insertion_code.is_none() || residue.insertion_code == shorthand.insertion_code)
        })
    }

    /// VMD's `within D of SEL`: atoms whose centre is at most D Å from a centre of SEL's, SEL
    /// included (`exwithin`: excluded). The grid holds SEL's atoms; the others outside SEL's
    /// box grown by D are passed over without a look-up.
    fn within(&self, of: &FixedBitSet, distance: f32, exclusive: bool) -> FixedBitSet {
        let atoms = &self.structure.atoms;
        let mut found = FixedBitSet::with_capacity(self.n());
        let centres: Vec<Vec4> = of.ones().map(|i| atoms[i].position.extend(0.0)).collect();
        if centres.is_empty() {
            return found;
        }
        let (lo, hi) = centres
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), c| (lo.min(c.truncate()), hi.max(c.truncate())));
        let (lo, hi) = (lo - Vec3::splat(distance), hi + Vec3::splat(distance));
        let grid = Grid::new(&centres, distance.max(0.5));
        let reach_squared = distance * distance;
        for (i, atom) in atoms.iter().enumerate() {
            let p = atom.position;
            if of.contains(i) || p.cmplt(lo).any() || p.cmpgt(hi).any() {
                continue;
            }
            let mut near = false;
            grid.near(p, distance, |run, _| {
                near = run.iter().any(|c| c.truncate().distance_squared(p) <= reach_squared);
                if near { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            });
            if near {
                found.insert(i);
            }
        }
        if !exclusive {
            found.union_with(of);
        }
        found
    }

    fn same(&self, key: SameKey, of: &FixedBitSet) -> FixedBitSet {
        let s = self.structure;
        match key {
            SameKey::Residue => {
                let mut residues = FixedBitSet::with_capacity(s.residues.len());
                for i in of.ones() {
                    residues.insert(s.atoms[i].residue as usize);
                }
                by_residue(s, |r| residues.contains(r))
            }
            SameKey::ResidueNumber => {
                let numbers: HashSet<i32> = of.ones().map(|i| s.residue_of(&s.atoms[i]).number).collect();
                by_residue(s, |r| numbers.contains(&s.residues[r].number))
            }
            SameKey::Text(field) => {
                let value = |i: usize| -> String {
                    let atom = &s.atoms[i];
                    let residue = s.residue_of(atom);
                    match field {
                        TextField::Name => atom.name.as_str().to_string(),
                        TextField::ResidueName => residue.name.as_str().to_string(),
                        TextField::Chain => s.chain_of(residue).id.clone(),
                        TextField::Segment => s.chain_of(residue).segment.clone(),
                        TextField::Element => atom.element.symbol().to_string(),
                        TextField::AltLoc => atom.alt_loc.map(String::from).unwrap_or_default(),
                    }
                };
                let values: HashSet<String> = of.ones().map(value).collect();
                by_atom(s, |i| values.contains(&value(i)))
            }
        }
    }
}
