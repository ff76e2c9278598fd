//! The ECS form of a molecule: chains, residues and atoms are entities. An atom points to its
//! residue and a residue to its chain; the way back goes through [`super::MoleculeEntities`]
//! and the structure's index ranges (a residue's atoms are contiguous). Plain components
//! rather than Bevy relationships: relationship hooks cost about 80 bytes per atom, which a
//! million-atom system cannot afford.

use crate::structure::Element;
use bevy::prelude::*;

/// Index of the atom in [`crate::structure::Structure::atoms`] and in the GPU atom buffers.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtomIndex(pub u32);

/// An atom's element.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtomElement(pub Element);

/// Atom centre in Å, in the structure file's frame.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct AtomPosition(pub Vec3);

/// Sphere radius in Å: van der Waals radius times [`RadiusScale`](super::RadiusScale).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct AtomRadius(pub f32);

/// Atom colour as sRGB bytes (alpha 255).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtomColor(pub [u8; 4]);

/// The residue an atom belongs to.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct InResidue(pub Entity);

/// Index of the residue in [`crate::structure::Structure::residues`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ResidueIndex(pub u32);

/// The chain a residue belongs to.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct InChain(pub Entity);

/// Index of the chain in [`crate::structure::Structure::chains`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChainIndex(pub u32);
