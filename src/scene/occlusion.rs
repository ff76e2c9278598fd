//! Ambient occlusion on the atom entities: whenever the atoms move (a new molecule, a radius
//! scale, a trajectory frame) or the settings change, each atom's [`AtomOcclusion`] is worked
//! out afresh from all spheres ([`crate::occlusion`]). Headless renders and recordings do it
//! at once, so every frame has its own; the window does it on a worker thread and shows the
//! previous occlusion until the new one is ready, so playback never waits for it. The
//! cartoon's spheres shadow and are shadowed alike, after the atoms.

use super::{AtomElement, AtomIndex, AtomPosition, AtomRadius, AtomRevision, CartoonShape, SurfaceShape, WorkTiming};
use crate::occlusion::{Occlusion, OcclusionSettings};
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};

/// The user's ambient-occlusion settings.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Deref, DerefMut)]
pub struct AmbientOcclusion(pub OcclusionSettings);

/// Per atom: its occlusion packed as the GPU reads it ([`Occlusion::pack_snorm8`]).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtomOcclusion(pub u32);

impl Default for AtomOcclusion {
    fn default() -> Self {
        Self(Occlusion::NONE.pack_snorm8())
    }
}

/// What the occlusion on the atoms was computed for (the atoms' geometry revision, none when
/// the settings occlude nothing, so that moving atoms costs nothing then), and the
/// computation under way.
#[derive(Resource, Default)]
pub struct OcclusionState {
    shown: Option<OcclusionKey>,
    running: Option<(OcclusionKey, Task<Vec<u32>>)>,
}

type OcclusionKey = (Option<u64>, OcclusionSettings);

type OccludedAtoms<'w, 's> = Query<
    'w,
    's,
    (&'static AtomIndex, &'static AtomPosition, &'static AtomRadius, &'static AtomElement, &'static mut AtomOcclusion),
>;

/// Each atom's sphere in structure order, then the cartoon's, as the occlusion maths takes them.
fn spheres(atoms: &OccludedAtoms, cartoon: &CartoonShape, surfaces: &SurfaceShape) -> Vec<Vec4> {
    let mut spheres = vec![Vec4::ZERO; atoms.iter().len()];
    // The atoms a surface wraps are not drawn as spheres, but the surface shadows what lies near
    // it (a ligand in its pocket): they occlude as their van der Waals spheres.
    let mut wrapped = vec![false; spheres.len()];
    for &a in surfaces.groups.iter().flatten() {
        if let Some(w) = wrapped.get_mut(a as usize) {
            *w = true;
        }
    }
    for (index, position, radius, element, _) in atoms {
        let i = index.0 as usize;
        if let Some(s) = spheres.get_mut(i) {
            let radius = if wrapped[i] { element.0.vdw_radius_angstrom() } else { radius.0 };
            // A hidden atom (radius 0) shadows nothing: the occlusion leaves out what is not finite.
            *s = if radius > 0.0 { position.0.extend(radius) } else { Vec4::splat(f32::NAN) };
        }
    }
    spheres.extend(cartoon.spheres());
    spheres
}

/// Writes the atoms' and the cartoon's occlusion, where `packed` was worked out for as many
/// spheres as there are now.
fn write(atoms: &mut OccludedAtoms, cartoon: &mut CartoonShape, packed: &[u32]) -> bool {
    let count = atoms.iter().len();
    if packed.len() != count + cartoon.cartoon.nodes.len() {
        return false;
    }
    atoms.par_iter_mut().for_each(|(index, _, _, _, mut occlusion)| {
        if let Some(&p) = packed.get(index.0 as usize) {
            occlusion.0 = p;
        }
    });
    cartoon.occlusion.clear();
    cartoon.occlusion.extend_from_slice(&packed[count..]);
    true
}

/// Works the atoms' occlusion out when the atoms or the settings changed.
pub fn update_ambient_occlusion(
    settings: Res<AmbientOcclusion>,
    timing: Res<WorkTiming>,
    mut state: ResMut<OcclusionState>,
    mut revision: ResMut<AtomRevision>,
    mut cartoon: ResMut<CartoonShape>,
    surfaces: Res<SurfaceShape>,
    mut atoms: OccludedAtoms,
) {
    // Off, the atoms keep the unoccluded value they were spawned with, whatever moves them.
    let wanted = (settings.active().then_some(revision.geometry), settings.0);
    if let Some((key, task)) = state.running.as_mut()
        && let Some(packed) = check_ready(task)
    {
        let key = *key;
        state.running = None;
        if write(&mut atoms, &mut cartoon, &packed) {
            state.shown = Some(key);
            revision.occlusion += 1;
        }
    }
    if state.shown == Some(wanted) || state.running.as_ref().is_some_and(|(key, _)| *key == wanted) {
        return;
    }
    match *timing {
        WorkTiming::Immediate => {
            let packed = settings.packed(&spheres(&atoms, &cartoon, &surfaces));
            write(&mut atoms, &mut cartoon, &packed);
            state.shown = Some(wanted);
            revision.occlusion += 1;
        }
        // One computation at a time: a newer frame waits for the one under way to finish.
        WorkTiming::Background if state.running.is_none() => {
            let (settings, spheres) = (settings.0, spheres(&atoms, &cartoon, &surfaces));
            let task = AsyncComputeTaskPool::get().spawn(async move { settings.packed(&spheres) });
            state.running = Some((wanted, task));
        }
        WorkTiming::Background => {}
    }
}
