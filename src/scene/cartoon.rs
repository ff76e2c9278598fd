//! The cartoon in the scene: `restyle_atoms` sets its [`Trace`] when the molecule or the style
//! changes, and `build_cartoon` rebuilds the tube through the trace atoms' current positions
//! and colours whenever they change (every trajectory frame), so that it follows playback and
//! movies. The renderer, picking and ambient occlusion read [`CartoonShape`] beside the atoms:
//! its nodes are spheres numbered after the structure's atoms, its segments bonds (cylinders or
//! ribbons) between them.

use super::{AtomColor, AtomPosition, AtomRadius, AtomRevision, MoleculeEntities};
use crate::occlusion::Occlusion;
use crate::primitive::cylinder::DrawnBond;
use crate::primitive::ribbon::RibbonSegment;
use crate::representation::cartoon::{Cartoon, Trace};
use bevy::prelude::*;

/// The cartoon as drawn.
#[derive(Resource, Clone, Debug, Default)]
pub struct CartoonShape {
    /// What the curve runs through (per molecule and style).
    pub trace: Trace,
    /// Moves with every new trace.
    pub trace_revision: u64,
    /// The tube at the atoms' current positions.
    pub cartoon: Cartoon,
    /// Per node, its residue's colour (its trace atom's, highlight included), sRGB.
    pub colors: Vec<[u8; 4]>,
    /// Per node, its ambient occlusion ([`Occlusion::pack_snorm8`]).
    pub occlusion: Vec<u32>,
    /// The tube's segments as cylinders between spheres: node `k` is sphere `atoms + k`, after
    /// the structure's atoms, as the GPU buffers number them. Then the tethers of bases drawn
    /// beside the tube: a stick from a sugar's C4' to its P's node.
    pub tube: Vec<DrawnBond>,
    /// The ribbons' segments, between nodes numbered so.
    pub ribbons: Vec<RibbonSegment>,
}

impl CartoonShape {
    /// Each node's sphere as ambient occlusion takes it
    /// ([`crate::representation::cartoon::CartoonNode::occluding_sphere`]).
    pub fn spheres(&self) -> impl Iterator<Item = Vec4> + '_ {
        self.cartoon.nodes.iter().map(|n| n.occluding_sphere())
    }

    /// A new trace (or none): the tube is rebuilt on the next frame.
    pub fn set_trace(&mut self, trace: Trace) {
        if self.trace != trace {
            self.trace = trace;
            self.trace_revision += 1;
        }
    }
}

/// Rebuilds the tube when the trace, the atoms' positions or their colours changed.
pub fn build_cartoon(
    mut shape: ResMut<CartoonShape>,
    mut revision: ResMut<AtomRevision>,
    entities: Res<MoleculeEntities>,
    atoms: Query<(&AtomPosition, &AtomColor, &AtomRadius)>,
    mut built: Local<Option<(u64, u64, u64)>>,
) {
    let key = (shape.trace_revision, revision.geometry, revision.colors);
    if *built == Some(key) {
        return;
    }
    *built = Some(key);
    if shape.trace.runs.is_empty() && shape.cartoon.nodes.is_empty() {
        return;
    }
    let atom = |a: u32| entities.atoms.get(a as usize).and_then(|&e| atoms.get(e).ok());
    let shape = &mut *shape;
    shape.cartoon.build(&shape.trace, |a| atom(a).map_or(Vec3::ZERO, |(p, _, _)| p.0));
    let nodes = &shape.cartoon.nodes;
    shape.colors.clear();
    shape.colors.extend(nodes.iter().map(|n| atom(n.atom).map_or([255; 4], |(_, c, _)| c.0)));
    // A new frame keeps the occlusion shown until the new one is worked out, as the atoms do.
    shape.occlusion.resize(nodes.len(), Occlusion::NONE.pack_snorm8());
    let first = entities.atoms.len() as u32;
    shape.tube.clear();
    shape.ribbons.clear();
    for s in &shape.cartoon.segments {
        let nodes = s.nodes.map(|k| first + k);
        match s.ribbon {
            Some(section) => shape.ribbons.push(RibbonSegment { nodes, radius: s.radius, section }),
            None => shape.tube.push(DrawnBond { atoms: nodes, radius: s.radius }),
        }
    }
    // A drawn sugar (its base shown beside the tube) is tethered at the radius it is drawn at.
    for &[p, sugar] in &shape.trace.tethers {
        let (Some(node), Some((_, _, radius))) = (shape.cartoon.node_at(p), atom(sugar)) else { continue };
        let radius = radius.0.min(shape.cartoon.nodes[node as usize].radius);
        if radius > 0.0 {
            shape.tube.push(DrawnBond { atoms: [sugar, first + node], radius });
        }
    }
    revision.cartoon += 1;
}
