//! Assembles a [`Structure`] chain by chain and residue by residue, so that every reader
//! produces the same consistent index ranges.

use super::{Atom, Chain, Element, Residue, ShortName, Structure};
use glam::Vec3;

/// Builds a [`Structure`] atom by atom, as the readers go through a file.
#[derive(Default)]
pub struct StructureBuilder {
    structure: Structure,
}

impl StructureBuilder {
    /// A builder with room for `atoms` atoms.
    pub fn with_capacity(atoms: usize) -> Self {
        let mut builder = Self::default();
        builder.structure.atoms.reserve(atoms);
        builder
    }

    /// Starts a new chain; the residues that follow belong to it.
    pub fn begin_chain(&mut self, id: &str) {
        self.begin_chain_in_segment(id, "");
    }

    /// Starts a new chain of a named segment (PDB columns 73-76).
    pub fn begin_chain_in_segment(&mut self, id: &str, segment: &str) {
        let s = &mut self.structure;
        let start = s.residues.len() as u32;
        s.chains.push(Chain { id: id.to_string(), segment: segment.to_string(), residues: start..start });
    }

    /// The chain residues now go into, if one was begun.
    pub fn current_chain(&self) -> Option<&Chain> {
        self.structure.chains.last()
    }

    /// Atoms pushed so far.
    pub fn atom_count(&self) -> usize {
        self.structure.atoms.len()
    }

    /// Records a bond the file states (PDB CONECT), by atom index.
    pub fn push_bond(&mut self, a: u32, b: u32) {
        self.structure.bonds.push([a, b]);
    }

    /// Starts a new residue in the current chain (a chain without an id is opened if none is).
    pub fn begin_residue(&mut self, name: ShortName<5>, number: i32, insertion_code: Option<char>) {
        if self.structure.chains.is_empty() {
            self.begin_chain("");
        }
        let s = &mut self.structure;
        let chain = s.chains.len() as u32 - 1;
        let start = s.atoms.len() as u32;
        s.residues.push(Residue { name, number, insertion_code, chain, atoms: start..start });
        s.chains.last_mut().expect("a chain was opened above").residues.end += 1;
    }

    /// Adds an atom to the current residue, with occupancy 1, no alternate location and its
    /// 1-based index for serial (for the reader to overwrite with what the file states).
    /// Panics if no residue was begun: a reader bug.
    pub fn push_atom(
        &mut self,
        name: ShortName<4>,
        element: Element,
        position: Vec3,
        b_factor: f32,
        hetero: bool,
    ) -> &mut Atom {
        let s = &mut self.structure;
        let residue = s.residues.len().checked_sub(1).expect("push_atom before begin_residue");
        let serial = i32::try_from(s.atoms.len() + 1).unwrap_or(i32::MAX);
        s.atoms.push(Atom {
            name,
            element,
            position,
            b_factor,
            occupancy: 1.0,
            serial,
            alt_loc: None,
            hetero,
            residue: residue as u32,
        });
        s.residues[residue].atoms.end += 1;
        s.atoms.last_mut().expect("pushed above")
    }

    /// The finished structure; residues and chains left without atoms are dropped.
    pub fn finish(mut self, model_count: usize) -> Structure {
        let s = &mut self.structure;
        if s.residues.iter().any(|r| r.atoms.is_empty()) || s.chains.iter().any(|c| c.residues.is_empty()) {
            compact(s);
        }
        s.model_count = model_count.max(1);
        self.structure
    }
}

/// Re-indexes after dropping empty residues and chains.
fn compact(s: &mut Structure) {
    let old_residues = std::mem::take(&mut s.residues);
    let old_chains = std::mem::take(&mut s.chains);
    let mut new_index = vec![u32::MAX; old_residues.len()];
    for chain in old_chains {
        let start = s.residues.len() as u32;
        for (i, residue) in old_residues[chain.residues.start as usize..chain.residues.end as usize].iter().enumerate()
        {
            if !residue.atoms.is_empty() {
                new_index[chain.residues.start as usize + i] = s.residues.len() as u32;
                let mut residue = residue.clone();
                residue.chain = s.chains.len() as u32;
                s.residues.push(residue);
            }
        }
        let end = s.residues.len() as u32;
        if end > start {
            s.chains.push(Chain { id: chain.id, segment: chain.segment, residues: start..end });
        }
    }
    for atom in &mut s.atoms {
        atom.residue = new_index[atom.residue as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_consistent_and_empty_groups_dropped() {
        let mut b = StructureBuilder::default();
        b.begin_chain("A");
        b.begin_residue(ShortName::new("ALA"), 1, None);
        b.push_atom(ShortName::new("CA"), Element::C, Vec3::ZERO, 0.0, false);
        b.begin_residue(ShortName::new("GLY"), 2, Some('A'));
        b.begin_chain("B");
        b.begin_chain("C");
        b.begin_residue(ShortName::new("HOH"), 3, None);
        b.push_atom(ShortName::new("O"), Element::O, Vec3::X, 0.0, true);
        let s = b.finish(0);
        assert_eq!(s.model_count, 1);
        assert_eq!(s.chains.len(), 2);
        assert_eq!(s.chains[1].id, "C");
        assert_eq!(s.residues.len(), 2);
        assert_eq!(s.residues[1].chain, 1);
        assert_eq!(s.atoms[1].residue, 1);
        assert_eq!(s.residues[1].atoms, 1..2);
        assert_eq!(s.chain_of(s.residue_of(&s.atoms[1])).id, "C");
    }
}
