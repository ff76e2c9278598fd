//! Secondary structure per trajectory frame (`--ss-per-frame`, the panel's switch; ChimeraX's
//! `coordset ... computeSs`): while it is on, DSSP assigns it afresh from the atoms' positions
//! whenever they move, and the cartoon and `--color ss` follow. Off, a trajectory keeps its
//! first frame's (the structure's own).

use super::{AtomPosition, AtomRevision, Molecule, MoleculeEntities};
use crate::structure::SecondaryStructure;
use bevy::prelude::*;

/// Whether the secondary structure is assigned afresh for every frame.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SecondaryPerFrame(pub bool);

/// The secondary structure of the atoms where they are now, while [`SecondaryPerFrame`] is
/// on (by residue index); `None` otherwise.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct FrameSecondary(pub Option<Vec<SecondaryStructure>>);

/// Assigns DSSP from the atoms' positions when they moved (or the switch turned on); written
/// only when the assignment changes, so that a frame with the same one restyles nothing.
pub fn assign_frame_secondary(
    per_frame: Res<SecondaryPerFrame>,
    molecule: Option<Res<Molecule>>,
    revision: Res<AtomRevision>,
    entities: Res<MoleculeEntities>,
    atoms: Query<&AtomPosition>,
    mut frame: ResMut<FrameSecondary>,
    mut assigned: Local<Option<u64>>,
) {
    let Some(molecule) = molecule.filter(|_| per_frame.0) else {
        *assigned = None;
        if frame.0.is_some() {
            frame.0 = None;
        }
        return;
    };
    if *assigned == Some(revision.geometry) && !per_frame.is_changed() {
        return;
    }
    *assigned = Some(revision.geometry);
    let structure = &molecule.structure;
    let positions: Vec<Vec3> = (0..structure.atoms.len())
        .map(|i| entities.atoms.get(i).and_then(|&e| atoms.get(e).ok()).map_or(structure.atoms[i].position, |p| p.0))
        .collect();
    // The positions are one per atom by construction; were they not, the frame keeps the
    // assignment it had, and the log says why.
    match crate::secondary::dssp::assign_at(structure, &positions) {
        Ok(secondary) if frame.0.as_ref() != Some(&secondary) => frame.0 = Some(secondary),
        Ok(_) => {}
        Err(error) => warn!("{error}"),
    }
}
