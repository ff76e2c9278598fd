//! The ECS form of a molecule: chains, residues and atoms are entities, linked by
//! relationships (despawning a chain despawns its residues and their atoms).

use crate::structure::Element;
use bevy::prelude::*;

/// Index of the atom in [`crate::structure::Structure::atoms`] and in the GPU atom buffers.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtomIndex(pub u32);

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

#[derive(Component, Debug)]
#[relationship(relationship_target = ResidueAtoms)]
pub struct InResidue(#[entities] pub Entity);

#[derive(Component, Debug, Default)]
#[relationship_target(relationship = InResidue, linked_spawn)]
pub struct ResidueAtoms(Vec<Entity>);

/// Index of the residue in [`crate::structure::Structure::residues`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ResidueIndex(pub u32);

#[derive(Component, Debug)]
#[relationship(relationship_target = ChainResidues)]
pub struct InChain(#[entities] pub Entity);

#[derive(Component, Debug, Default)]
#[relationship_target(relationship = InChain, linked_spawn)]
pub struct ChainResidues(Vec<Entity>);

/// Index of the chain in [`crate::structure::Structure::chains`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ChainIndex(pub u32);
