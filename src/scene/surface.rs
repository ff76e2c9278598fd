//! The molecular surfaces in the scene: `restyle_atoms` sets the atoms each surface wraps (one
//! per `surface` base or rule, [`crate::representation::style::AtomStyles::surfaces`]);
//! `build_surfaces` builds their distance grids whenever those atoms, their positions (every
//! trajectory frame) or the probe and resolution change (in the window on a worker thread, as
//! occlusion is), and recolours them when their colours change, each grid point taking its
//! nearest atom's colour. The renderer and picking
//! read [`SurfaceShape`].

use super::{
    AmbientOcclusion, AtomColor, AtomElement, AtomPosition, AtomRevision, MoleculeEntities, MoleculeStyle, WorkTiming,
};
use crate::primitive::surface::{Atlas, tiles};
use crate::surface::{SurfaceError, SurfaceField, default_resolution, ses::solvent_excluded};
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};

/// One surface as built.
#[derive(Clone, Debug)]
pub struct BuiltSurface {
    /// Its signed distance grid.
    pub field: SurfaceField,
    /// Its atoms (structure indices): the field's input `i` is atom `atoms[i]`.
    pub atoms: Vec<u32>,
    /// Its tiles' first cells ([`tiles`]).
    pub tiles: Vec<[u32; 3]>,
}

/// The surfaces as drawn.
#[derive(Resource, Clone, Debug, Default)]
pub struct SurfaceShape {
    /// Each surface's atoms, structure indices.
    pub groups: Vec<Vec<u32>>,
    /// Moves with every new set of groups.
    pub groups_revision: u64,
    /// The surfaces built from them (a group that could not be built has none).
    pub surfaces: Vec<BuiltSurface>,
    /// Where each surface's grid lies in the GPU's atlas.
    pub atlas: Atlas,
    /// The atlas's distances (16-bit floats), per texel.
    pub distances: Vec<u16>,
    /// The atlas's colours (sRGB bytes), per texel.
    pub colors: Vec<[u8; 4]>,
    /// Whether the surfaces are shaded by their own ambient occlusion.
    pub occluded: bool,
}

impl SurfaceShape {
    /// New groups (or none): the surfaces are rebuilt on the next frame.
    pub fn set_groups(&mut self, groups: Vec<Vec<u32>>) {
        if self.groups != groups {
            self.groups = groups;
            self.groups_revision += 1;
        }
    }

    /// The records the surfaces take ([`crate::primitive::surface`]: each surface's near and
    /// far whole records, then its tiles).
    pub fn record_count(&self) -> usize {
        self.surfaces.iter().map(|s| 2 + s.tiles.len()).sum()
    }
}

/// The surfaces' grid sizes, in the atlas's order.
fn grids(surfaces: &[BuiltSurface]) -> Vec<[usize; 3]> {
    surfaces.iter().map(|s| s.field.dims).collect()
}

/// A distance as the atlas holds it: clamped to what matters (well past the steps a march
/// takes), as a 16-bit float.
fn atlas_distance(d: f32) -> u16 {
    half::f16::from_f32(d.clamp(-64.0, 64.0)).to_bits()
}

/// Builds the surfaces of `groups` (each group's atoms with their spheres: centre, van der
/// Waals radius): each at the asked resolution or its own by atom count, coarsened where its
/// grid would be too large (the warning says to what).
pub fn build(
    groups: &[(Vec<u32>, Vec<Vec4>)],
    probe: f32,
    resolution: Option<f32>,
) -> (Vec<BuiltSurface>, Vec<String>) {
    let mut surfaces = Vec::new();
    let mut warnings = Vec::new();
    for (atoms, spheres) in groups {
        let atoms = atoms.clone();
        let spacing = resolution.unwrap_or_else(|| default_resolution(atoms.len()));
        let field = match solvent_excluded(spheres, probe, spacing) {
            Err(SurfaceError::TooLarge { coarsest, .. }) => {
                warnings.push(format!(
                    "a surface of {} atoms at {spacing} Å takes too many grid points: built at {coarsest:.2} Å",
                    atoms.len()
                ));
                solvent_excluded(spheres, probe, coarsest)
            }
            built => built,
        };
        match field {
            Ok(field) => {
                let tiles = tiles(&field);
                surfaces.push(BuiltSurface { field, atoms, tiles });
            }
            Err(e) => warnings.push(format!("a surface of {} atoms: {e}", atoms.len())),
        }
    }
    (surfaces, warnings)
}

/// Surfaces built with their atlas, ready to show: what a build (in the frame or on a worker
/// thread) hands back.
pub struct BuiltSurfaces {
    surfaces: Vec<BuiltSurface>,
    atlas: Atlas,
    distances: Vec<u16>,
    warnings: Vec<String>,
}

/// Builds the surfaces of `groups` (each group's atoms with their spheres) and lays them out
/// in the atlas (none if they do not fit it, with the warning).
pub fn build_with_atlas(groups: &[(Vec<u32>, Vec<Vec4>)], probe: f32, resolution: Option<f32>) -> BuiltSurfaces {
    let (mut surfaces, mut warnings) = build(groups, probe, resolution);
    let grids = grids(&surfaces);
    let (atlas, distances) = match Atlas::pack(&grids) {
        Ok(atlas) => {
            let distances =
                atlas.fill(&grids, atlas_distance(64.0), |s, i| atlas_distance(surfaces[s].field.values[i]));
            (atlas, distances)
        }
        Err(e) => {
            warnings.push(e.to_string());
            surfaces.clear();
            (Atlas::default(), Vec::new())
        }
    };
    BuiltSurfaces { surfaces, atlas, distances, warnings }
}

/// What the surfaces shown were built for (their groups, the atoms' geometry, the probe and
/// resolution, whether they are occluded), and the build under way.
#[derive(Resource, Default)]
pub struct SurfaceWork {
    shown: Option<SurfaceKey>,
    running: Option<(SurfaceKey, Task<BuiltSurfaces>)>,
}

type SurfaceKey = (u64, u64, [u32; 2], bool);

/// Shows surfaces built for `key`.
fn install(
    shape: &mut SurfaceShape,
    work: &mut SurfaceWork,
    revision: &mut AtomRevision,
    built: BuiltSurfaces,
    key: SurfaceKey,
) {
    for warning in &built.warnings {
        warn!("{warning}");
    }
    (shape.surfaces, shape.atlas, shape.distances) = (built.surfaces, built.atlas, built.distances);
    shape.occluded = key.3;
    work.shown = Some(key);
    revision.surface += 1;
}

/// Rebuilds the surfaces when their atoms, the atoms' positions or the surface sizes changed
/// (in the frame, or on a worker thread in the window, as [`WorkTiming`] says: one build at a
/// time, the newest wanted next), and recolours them when the atoms' colours did.
pub fn build_surfaces(
    mut shape: ResMut<SurfaceShape>,
    mut revision: ResMut<AtomRevision>,
    mut work: ResMut<SurfaceWork>,
    timing: Res<WorkTiming>,
    style: Res<MoleculeStyle>,
    occlusion: Res<AmbientOcclusion>,
    entities: Res<MoleculeEntities>,
    atoms: Query<(&AtomPosition, &AtomColor, &AtomElement)>,
    mut colored: Local<Option<(u64, u64)>>,
) {
    let sizes = style.sizes;
    let resolution = sizes.surface_resolution.unwrap_or(0.0).to_bits();
    let wanted = (shape.groups_revision, revision.geometry, [sizes.probe.to_bits(), resolution], occlusion.enabled);
    let atom = |a: u32| entities.atoms.get(a as usize).and_then(|&e| atoms.get(e).ok());
    let shape = &mut *shape;
    if let Some((key, task)) = work.running.as_mut()
        && let Some(built) = check_ready(task)
    {
        let key = *key;
        work.running = None;
        install(shape, &mut work, &mut revision, built, key);
    }
    let idle = shape.groups.is_empty() && shape.surfaces.is_empty();
    let current = work.shown == Some(wanted) || work.running.as_ref().is_some_and(|(key, _)| *key == wanted);
    // A worker busy with an older frame: the newest is gathered once it is free, not every frame.
    let busy = *timing == WorkTiming::Background && work.running.is_some();
    if !current && !idle && !busy {
        // Each group's atoms with their spheres (centre, van der Waals radius), as they are now.
        let groups: Vec<(Vec<u32>, Vec<Vec4>)> = shape
            .groups
            .iter()
            .map(|g| {
                g.iter()
                    .filter_map(|&a| Some((a, atom(a).map(|(p, _, e)| p.0.extend(e.0.vdw_radius_angstrom()))?)))
                    .unzip()
            })
            .collect();
        let (probe, resolution) = (sizes.probe, sizes.surface_resolution);
        match *timing {
            WorkTiming::Immediate => {
                install(shape, &mut work, &mut revision, build_with_atlas(&groups, probe, resolution), wanted)
            }
            WorkTiming::Background => {
                let task =
                    AsyncComputeTaskPool::get().spawn(async move { build_with_atlas(&groups, probe, resolution) });
                work.running = Some((wanted, task));
            }
        }
    } else if idle {
        work.shown = Some(wanted);
    }
    let color_key = (revision.surface, revision.colors);
    if *colored == Some(color_key) {
        return;
    }
    *colored = Some(color_key);
    let surfaces = &shape.surfaces;
    let color = |s: usize, i: usize| {
        let surface = &surfaces[s];
        let nearest = surface.field.nearest[i];
        surface.atoms.get(nearest as usize).and_then(|&a| atom(a)).map_or([255; 4], |(_, c, _)| c.0)
    };
    shape.colors = shape.atlas.fill(&grids(&shape.surfaces), [255; 4], color);
    revision.surface_colors += 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_group_is_its_own_surface_and_an_empty_one_is_none() {
        let spheres = [Vec4::new(0.0, 0.0, 0.0, 1.7), Vec4::new(8.0, 0.0, 0.0, 1.5)];
        let groups = [(vec![0], vec![spheres[0]]), (vec![1], vec![spheres[1]]), (vec![], vec![])];
        let (surfaces, warnings) = build(&groups, 1.4, Some(0.5));
        assert_eq!(surfaces.len(), 2);
        assert_eq!(surfaces[1].atoms, [1]);
        assert!(warnings.len() == 1 && warnings[0].contains("no atoms"), "{warnings:?}");
        assert!(surfaces.iter().all(|s| !s.tiles.is_empty()));
    }
}
