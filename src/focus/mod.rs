//! Focus as part of the camera: autofocus puts the focal plane on the selected atoms, at
//! the view depth of their centroid or of their nearest atom surface (with nothing selected, on
//! the molecule's centre), and keeps it there as the camera or the atoms move, through a focus
//! pull rather than a jump. Manual focus (the slider, a click on an atom) switches it off.

pub mod pull;

pub use pull::FocusPull;

use crate::render::DepthOfFieldSettings;
use crate::scene::{AtomBounds, AtomPosition, AtomRadius, Highlight, Molecule, MoleculeEntities, SceneSystems};
use crate::selection::{Selection, SelectionError};
use crate::structure::Structure;
use bevy::prelude::*;

/// The viewer's selection: a set of atoms, the residues that hold them, and the typed selection
/// they came from (clicks select whole residues; a typed selection any atoms).
#[derive(Resource, Default, Clone, Debug, PartialEq)]
pub struct SelectedAtoms {
    /// The typed selection, when one names exactly the atoms.
    pub selection: Option<Selection>,
    /// Structure atom indices, in file order.
    pub atoms: Vec<u32>,
    /// The residues that hold them: in the order picked for clicks, in file order for a typed
    /// selection.
    pub residues: Vec<u32>,
}

impl SelectedAtoms {
    /// What a typed selection selects; selecting nothing is an error.
    pub fn typed(structure: &Structure, selection: Selection) -> Result<Self, SelectionError> {
        let atoms = selection.atoms(structure)?;
        let residues = atoms.residues(structure);
        Ok(Self { atoms: atoms.indices().collect(), residues, selection: Some(selection) })
    }

    /// Just this residue, with the selection that names it.
    pub fn only(structure: &Structure, residue: u32) -> Self {
        let selection = Selection::of_residue(structure, &structure.residues[residue as usize]);
        Self {
            selection: Some(selection),
            atoms: structure.residues[residue as usize].atoms.clone().collect(),
            residues: vec![residue],
        }
    }

    /// Adds the residue's atoms, or takes them out if the residue is already selected
    /// (shift-click).
    pub fn toggled(&self, structure: &Structure, residue: u32) -> Self {
        let mut residues = self.residues.clone();
        let range = structure.residues[residue as usize].atoms.clone();
        let mut atoms: Vec<u32> = self.atoms.iter().copied().filter(|a| !range.contains(a)).collect();
        match residues.iter().position(|&r| r == residue) {
            Some(i) => {
                residues.remove(i);
            }
            None => {
                residues.push(residue);
                atoms.extend(range);
                atoms.sort_unstable();
            }
        }
        match residues[..] {
            [one] if atoms.len() == structure.residues[one as usize].atoms.len() => Self::only(structure, one),
            _ => Self { selection: None, atoms, residues },
        }
    }

    /// The residue `step` places after (or before) the last one picked, wrapping around the
    /// structure; the first residue when nothing is selected.
    pub fn stepped(&self, structure: &Structure, step: i64) -> Option<Self> {
        let count = structure.residues.len() as i64;
        let next = match self.residues.last() {
            Some(&r) => (r as i64 + step).rem_euclid(count.max(1)),
            None => 0,
        };
        (count > 0).then(|| Self::only(structure, next as u32))
    }

    /// Whether the residue holds a selected atom.
    pub fn contains(&self, residue: u32) -> bool {
        self.residues.contains(&residue)
    }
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
    /// Whether the selection (or, with none, the molecule's centre) drives the focus now.
    pub enabled: bool,
    /// Where on the selection the focal plane goes.
    pub point: FocusPoint,
    /// How long a focus pull takes, s.
    pub pull_duration: f32,
    /// The pull in progress; starts from the lens's current focus when autofocus takes over.
    pub pull: Option<FocusPull>,
    /// The focus distance the pull is heading for, Å (shown in the panel).
    pub target: Option<f32>,
}

impl Default for Autofocus {
    fn default() -> Self {
        Self { enabled: true, point: FocusPoint::Centroid, pull_duration: 0.6, pull: None, target: None }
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

/// Autofocus on the selected atoms, and their highlight.
pub struct FocusPlugin;

impl Plugin for FocusPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<SelectedAtoms>().add_systems(
            PostUpdate,
            (
                (engage_autofocus_on_new_selection, autofocus_on_selection_or_molecule)
                    .chain()
                    .after(bevy::transform::TransformSystems::Propagate),
                highlight_selection.run_if(resource_changed::<SelectedAtoms>).before(SceneSystems::Style),
            ),
        );
    }
}

/// Picking a residue means "look here": a new selection switches autofocus back on.
fn engage_autofocus_on_new_selection(selected: Res<SelectedAtoms>, mut cameras: Query<&mut Autofocus>) {
    if !selected.is_changed() || selected.atoms.is_empty() {
        return;
    }
    for mut autofocus in &mut cameras {
        if !autofocus.enabled {
            autofocus.enabled = true;
        }
    }
}

fn highlight_selection(selected: Res<SelectedAtoms>, mut highlight: ResMut<Highlight>) {
    if highlight.0 != selected.atoms {
        highlight.0 = selected.atoms.clone();
    }
}

fn autofocus_on_selection_or_molecule(
    time: Res<Time>,
    molecule: Option<Res<Molecule>>,
    selected: Res<SelectedAtoms>,
    bounds: Res<AtomBounds>,
    entities: Res<MoleculeEntities>,
    atoms: Query<(&AtomPosition, &AtomRadius)>,
    mut cameras: Query<(&GlobalTransform, &mut Autofocus, &mut DepthOfFieldSettings)>,
) {
    if molecule.is_none() {
        return;
    }
    for (transform, mut autofocus, mut dof) in &mut cameras {
        if !autofocus.enabled {
            if autofocus.pull.is_some() || autofocus.target.is_some() {
                (autofocus.pull, autofocus.target) = (None, None);
            }
            continue;
        }
        let (eye, forward) = (transform.translation(), transform.forward().as_vec3());
        let target = if selected.atoms.is_empty() {
            // Nothing selected: the molecule's centre, so that a molecule opens in focus and
            // stays so as one zooms and orbits.
            bounds.0.map(|(centre, _)| forward.dot(centre - eye))
        } else {
            let selected_atoms = selected
                .atoms
                .iter()
                .filter_map(|&i| entities.atoms.get(i as usize))
                .filter_map(|&e| atoms.get(e).ok());
            focus_target(eye, forward, autofocus.point, selected_atoms.map(|(p, r)| (p.0, r.0)))
        };
        let Some(target) = target.map(|t| t.max(0.01)) else { continue };
        autofocus.target = Some(target);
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

    fn three_residues() -> Structure {
        let mut b = crate::structure::StructureBuilder::default();
        b.begin_chain("A");
        for number in [5, 6, 7] {
            b.begin_residue(crate::structure::ShortName::new("ALA"), number, None);
            b.push_atom(crate::structure::ShortName::new("CA"), crate::structure::Element::C, Vec3::ZERO, 0.0, false);
        }
        b.finish(1)
    }

    #[test]
    fn clicks_and_steps_edit_the_selection() {
        let s = three_residues();
        let one = SelectedAtoms::only(&s, 1);
        assert_eq!(one.selection.as_ref().map(|s| s.to_string()).as_deref(), Some("A:6"));
        let two = one.toggled(&s, 2);
        assert_eq!((two.residues.as_slice(), two.selection.is_none()), ([1, 2].as_slice(), true));
        assert_eq!(two.atoms, [1, 2]);
        let back = two.toggled(&s, 1);
        assert_eq!(back, SelectedAtoms::only(&s, 2));
        assert_eq!(back.stepped(&s, 1).unwrap(), SelectedAtoms::only(&s, 0), "wraps");
        assert_eq!(back.stepped(&s, -1).unwrap(), SelectedAtoms::only(&s, 1));
        assert_eq!(SelectedAtoms::default().stepped(&s, -1).unwrap(), SelectedAtoms::only(&s, 0));
        assert!(SelectedAtoms::default().stepped(&Structure::default(), 1).is_none());
    }
}
