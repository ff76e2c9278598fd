//! Focus as part of the camera: autofocus puts the focal plane on the selected residues, at
//! the view depth of their centroid or of their nearest atom surface, and keeps it there as the
//! camera (or, later, the atoms) move, through a focus pull rather than a jump. Manual focus
//! (the slider, a click on an atom) switches autofocus off.

pub mod pull;

pub use pull::FocusPull;

use crate::render::DepthOfFieldSettings;
use crate::scene::{AtomPosition, AtomRadius, Molecule, MoleculeEntities};
use crate::selection::Selection;
use bevy::prelude::*;

/// The residues the user selected (structure indices) and the selection they came from.
#[derive(Resource, Default, Clone, Debug)]
pub struct SelectedResidues {
    pub selection: Option<Selection>,
    pub residues: Vec<u32>,
}

/// Where on the selection the focal plane goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FocusPoint {
    /// The view depth of the selection's centroid.
    #[default]
    Centroid,
    /// The nearest point of any selected atom's sphere.
    NearestSurface,
}

/// Put on a camera with [`DepthOfFieldSettings`] to let the selection drive its focus.
#[derive(Component, Clone, Copy, Debug)]
pub struct Autofocus {
    pub enabled: bool,
    pub point: FocusPoint,
    /// How long a focus pull takes, s.
    pub pull_duration: f32,
    /// The pull in progress; starts from the lens's current focus when autofocus takes over.
    pub pull: Option<FocusPull>,
}

impl Default for Autofocus {
    fn default() -> Self {
        Self { enabled: true, point: FocusPoint::Centroid, pull_duration: 0.6, pull: None }
    }
}

/// The focus distance autofocus aims at: view depth of the selection's centroid or nearest
/// surface, from a camera at `eye` looking along `forward`.
pub fn focus_target(
    eye: Vec3,
    forward: Vec3,
    point: FocusPoint,
    atoms: impl Iterator<Item = (Vec3, f32)>,
) -> Option<f32> {
    let (mut sum, mut n, mut nearest) = (Vec3::ZERO, 0usize, f32::INFINITY);
    for (centre, radius) in atoms {
        sum += centre;
        n += 1;
        nearest = nearest.min(forward.dot(centre - eye) - radius);
    }
    (n > 0).then(|| match point {
        FocusPoint::Centroid => forward.dot(sum / n as f32 - eye),
        FocusPoint::NearestSurface => nearest,
    })
}

pub struct FocusPlugin;

impl Plugin for FocusPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<SelectedResidues>()
            .add_systems(PostUpdate, autofocus_on_selection.after(bevy::transform::TransformSystems::Propagate));
    }
}

fn autofocus_on_selection(
    time: Res<Time>,
    molecule: Option<Res<Molecule>>,
    selected: Res<SelectedResidues>,
    entities: Res<MoleculeEntities>,
    atoms: Query<(&AtomPosition, &AtomRadius)>,
    mut cameras: Query<(&GlobalTransform, &mut Autofocus, &mut DepthOfFieldSettings)>,
) {
    let Some(molecule) = molecule else { return };
    if selected.residues.is_empty() {
        return;
    }
    let structure = &molecule.structure;
    for (transform, mut autofocus, mut dof) in &mut cameras {
        if !autofocus.enabled {
            autofocus.pull = None;
            continue;
        }
        let selected_atoms = selected.residues.iter().flat_map(|&r| {
            let range = structure.residues[r as usize].atoms.clone();
            range.filter_map(|i| entities.atoms.get(i as usize)).filter_map(|&e| atoms.get(e).ok())
        });
        let target = focus_target(
            transform.translation(),
            transform.forward().as_vec3(),
            autofocus.point,
            selected_atoms.map(|(p, r)| (p.0, r.0)),
        );
        let Some(target) = target.map(|t| t.max(0.01)) else { continue };
        let duration = autofocus.pull_duration;
        let pull = autofocus.pull.get_or_insert(FocusPull::at(dof.lens.focus_distance));
        let value = pull.step(target, time.delta_secs(), duration);
        // Written only when it moves, so a still view keeps refining the reference.
        if dof.lens.focus_distance != value {
            dof.lens.focus_distance = value;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_view_depths() {
        let atoms = [(Vec3::new(1.0, 0.0, -10.0), 1.5), (Vec3::new(-1.0, 2.0, -14.0), 1.0)];
        let centroid = focus_target(Vec3::ZERO, Vec3::NEG_Z, FocusPoint::Centroid, atoms.into_iter()).unwrap();
        assert!((centroid - 12.0).abs() < 1e-5);
        let surface = focus_target(Vec3::ZERO, Vec3::NEG_Z, FocusPoint::NearestSurface, atoms.into_iter()).unwrap();
        assert!((surface - 8.5).abs() < 1e-5);
        assert!(focus_target(Vec3::ZERO, Vec3::NEG_Z, FocusPoint::Centroid, std::iter::empty()).is_none());
    }
}
