//! Molecular structures as plain data: atoms, residues and chains, read from PDB, mmCIF and
//! GRO files. No Bevy here: the scene room turns a [`Structure`] into entities.

mod builder;
mod cell;
pub mod element;
mod error;
pub(crate) mod gro;
pub mod hybrid36;
mod load;
mod mmcif;
mod name;
pub(crate) mod pdb;
mod records;
mod secondary;
pub mod table;

pub use builder::StructureBuilder;
pub use cell::UnitCell;
pub use element::{Element, infer_element};
pub use error::LoadError;
pub use load::{Format, Loaded, load_bytes, load_path};
pub use name::ShortName;
pub use secondary::SecondaryStructure;

use glam::Vec3;
use std::ops::Range;

/// One atom. Positions are in Å in the file's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The atom name (`CA`).
    pub name: ShortName<4>,
    /// Its element.
    pub element: Element,
    /// Position, Å.
    pub position: Vec3,
    /// Temperature factor, Å².
    pub b_factor: f32,
    /// Occupancy (1 where the file gives none).
    pub occupancy: f32,
    /// The file's atom serial (PDB columns 7-11, mmCIF `id`; the 1-based index where the file
    /// numbers atoms by position, as GRO does).
    pub serial: i32,
    /// The alternate location indicator, for atoms the file gives several positions.
    pub alt_loc: Option<char>,
    /// `HETATM` in PDB, a non-polymer group in mmCIF.
    pub hetero: bool,
    /// Index into [`Structure::residues`].
    pub residue: u32,
}

/// One residue: a run of atoms.
#[derive(Clone, Debug, PartialEq)]
pub struct Residue {
    /// The residue name (`ALA`, `HEM`).
    pub name: ShortName<5>,
    /// The residue number, as the file writes it (unwrapped where the file wraps it).
    pub number: i32,
    /// The PDB insertion code.
    pub insertion_code: Option<char>,
    /// Index into [`Structure::chains`].
    pub chain: u32,
    /// Its atoms, indices into [`Structure::atoms`].
    pub atoms: Range<u32>,
}

/// One chain: a run of residues.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Empty for files without chain identifiers (GRO, many MD-written PDB files).
    pub id: String,
    /// The segment identifier (PDB columns 73-76, VMD's `segid`); empty where there is none.
    pub segment: String,
    /// Its residues, indices into [`Structure::residues`].
    pub residues: Range<u32>,
}

/// A molecular structure: the first model of a file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Structure {
    /// Every atom, in file order.
    pub atoms: Vec<Atom>,
    /// Every residue, in file order.
    pub residues: Vec<Residue>,
    /// Every chain, in file order.
    pub chains: Vec<Chain>,
    /// Models (PDB `MODEL`) or frames (GRO) in the file; the structure holds the first.
    pub model_count: usize,
    /// Bonds the file states (PDB `CONECT`), as pairs of atom indices, each once.
    pub bonds: Vec<[u32; 2]>,
    /// Each residue's secondary structure, by residue index, where the file states it.
    pub secondary: Option<Vec<SecondaryStructure>>,
    /// The periodic box, where the file states one (GRO's box line, PDB `CRYST1`, mmCIF `cell`).
    pub cell: Option<UnitCell>,
}

impl Structure {
    /// The residue an atom belongs to.
    pub fn residue_of(&self, atom: &Atom) -> &Residue {
        &self.residues[atom.residue as usize]
    }

    /// The chain a residue belongs to.
    pub fn chain_of(&self, residue: &Residue) -> &Chain {
        &self.chains[residue.chain as usize]
    }

    /// The smallest axis-aligned box around the atom centres, as (min, max).
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = self.atoms.first()?.position;
        Some(self.atoms.iter().fold((first, first), |(lo, hi), a| (lo.min(a.position), hi.max(a.position))))
    }

    /// A sphere around every atom centre (the box's circumsphere): centre and radius in Å.
    pub fn bounding_sphere(&self) -> Option<(Vec3, f32)> {
        let (lo, hi) = self.bounds()?;
        let centre = (lo + hi) * 0.5;
        let radius = self.atoms.iter().map(|a| a.position.distance_squared(centre)).fold(0.0f32, f32::max).sqrt();
        Some((centre, radius))
    }

    /// Where [`Structure::replicate`] puts each copy: the translation of copy `c`. Copy `c`'s
    /// atoms are this structure's atoms, in order, moved by it.
    pub fn replica_offsets(&self, copies: usize) -> Vec<Vec3> {
        let (lo, hi) = self.bounds().unwrap_or_default();
        let spacing = (hi - lo) + Vec3::splat(4.0);
        let side = (copies as f64).cbrt().ceil() as usize;
        (0..copies)
            .map(|copy| {
                let cell =
                    Vec3::new((copy % side) as f32, ((copy / side) % side) as f32, (copy / (side * side)) as f32);
                cell * spacing
            })
            .collect()
    }

    /// `copies` copies of this structure tiled on a cubic grid, each copy with its own chains:
    /// a benchmark input of millions of atoms made from a real molecule.
    pub fn replicate(&self, copies: usize) -> Structure {
        if self.atoms.is_empty() {
            return self.clone();
        }
        let mut out = StructureBuilder::with_capacity(self.atoms.len() * copies);
        for (copy, offset) in self.replica_offsets(copies).into_iter().enumerate() {
            for chain in &self.chains {
                out.begin_chain_in_segment(&format!("{}{}", chain.id, copy), &chain.segment);
                for residue in &self.residues[chain.residues.start as usize..chain.residues.end as usize] {
                    out.begin_residue(residue.name, residue.number, residue.insertion_code);
                    for atom in &self.atoms[residue.atoms.start as usize..residue.atoms.end as usize] {
                        let copy =
                            out.push_atom(atom.name, atom.element, atom.position + offset, atom.b_factor, atom.hetero);
                        (copy.occupancy, copy.alt_loc) = (atom.occupancy, atom.alt_loc);
                    }
                }
            }
        }
        let n = self.atoms.len() as u32;
        for copy in 0..copies as u32 {
            for &[a, b] in &self.bonds {
                out.push_bond(a + copy * n, b + copy * n);
            }
        }
        out.finish(self.model_count)
    }
}
