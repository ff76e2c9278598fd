//! Labels and distances in the scene: resolved against the molecule, projected through a
//! camera, each label's anchor tested against what is drawn in front of it. The window draws
//! the result with egui, a headless render over its image (`annotate::overlay`).

use super::ray_cast::PickTargets;
use super::{AtomPositions, Molecule};
use crate::annotate::Annotations;
use crate::annotate::overlay::{ScreenLabel, ScreenLine};
use bevy::prelude::*;

/// What is drawn over this scene's views.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct SceneAnnotations(pub Annotations);

/// The first atom of a distance being measured in the window (ctrl + shift + click), until the
/// second is clicked.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct PendingDistance(pub Option<u32>);

impl PendingDistance {
    /// Takes a clicked atom: the first end, or the second, which makes the distance.
    pub fn click(&mut self, atom: u32, annotations: &mut Annotations) {
        match self.0.take() {
            Some(first) if first != atom => {
                annotations.distances.push(crate::annotate::Distance { a: vec![first], b: vec![atom] });
            }
            Some(_) => {}
            None => self.0 = Some(atom),
        }
    }
}

/// A label is hidden where the ray from the eye to its anchor meets another residue more than
/// this in front of the anchor, Å: the ribbon through a CA (at most about 2 Å across) and its
/// neighbours' bonds to it never hide it.
pub const LABEL_CLEARANCE: f32 = 3.0;

/// A camera as the overlay projects through it: clip space from world, its eye, and the image
/// size in pixels.
#[derive(Clone, Copy, Debug)]
pub struct OverlayView {
    /// The camera's projection times its view matrix.
    pub clip_from_world: Mat4,
    /// The eye, Å.
    pub eye: Vec3,
    /// The image, pixels.
    pub size: Vec2,
}

impl OverlayView {
    /// The view of a camera (its projection as it is drawn, off-centre or not) onto an image
    /// of `size` pixels.
    pub fn of(camera: &Camera, transform: &GlobalTransform, size: Vec2) -> Self {
        let clip_from_world = camera.clip_from_view() * transform.to_matrix().inverse();
        Self { clip_from_world, eye: transform.translation(), size }
    }

    /// Where `point` projects, pixels from the top left, and its depth; `None` behind the eye.
    pub fn project(&self, point: Vec3) -> Option<(Vec2, f32)> {
        let clip = self.clip_from_world * point.extend(1.0);
        (clip.w > 1e-4).then(|| {
            let ndc = clip.truncate().truncate() / clip.w;
            (Vec2::new((ndc.x + 1.0) * 0.5 * self.size.x, (1.0 - ndc.y) * 0.5 * self.size.y), clip.w)
        })
    }
}

/// The annotations as `view` sees them: the labels in front of the eye (and, without
/// `show_occluded`, not hidden by the molecule: what the ray to the anchor meets first is the
/// anchor's own residue, or lies within [`LABEL_CLEARANCE`] of it), the distances' lines and
/// captions. `residue` gives an atom's residue.
pub fn screen_annotations(
    annotations: &Annotations,
    view: &OverlayView,
    position: impl Fn(u32) -> Option<Vec3>,
    residue: impl Fn(u32) -> Option<u32>,
    targets: &PickTargets,
) -> (Vec<ScreenLabel>, Vec<ScreenLine>) {
    let visible = |atom: u32, anchor: Vec3| {
        let to = anchor - view.eye;
        let (distance, dir) = (to.length(), to.normalize_or_zero());
        annotations.show_occluded
            || targets.first_hit(view.eye, dir).is_none_or(|(hit, t)| {
                t >= distance - LABEL_CLEARANCE || (residue(hit).is_some() && residue(hit) == residue(atom))
            })
    };
    let labels = annotations
        .labels
        .iter()
        .filter_map(|label| {
            let anchor = position(label.atom)?;
            let (pixel, depth) = view.project(anchor)?;
            visible(label.atom, anchor).then(|| ScreenLabel { text: label.text.clone(), anchor: pixel, depth })
        })
        .collect();
    let lines = annotations
        .distances
        .iter()
        .filter_map(|distance| {
            let [a, b] = distance.centres(|i| position(i).unwrap_or(Vec3::NAN));
            let ends = [view.project(a.as_vec3())?.0, view.project(b.as_vec3())?.0];
            ends.iter()
                .all(|e| e.is_finite())
                .then(|| ScreenLine { ends, caption: crate::annotate::Distance::caption(a.distance(b)) })
        })
        .collect();
    (labels, lines)
}

/// [`screen_annotations`] for `camera`, onto an image of `size`.
pub fn camera_annotations(
    In((camera, size)): In<(Entity, Vec2)>,
    annotations: Res<SceneAnnotations>,
    cameras: Query<(&Camera, &GlobalTransform)>,
    positions: AtomPositions,
    molecule: Option<Res<Molecule>>,
    targets: PickTargets,
) -> (Vec<ScreenLabel>, Vec<ScreenLine>) {
    let Ok((camera, transform)) = cameras.get(camera) else { return Default::default() };
    let view = OverlayView::of(camera, transform, size);
    let residue = |i: u32| Some(molecule.as_ref()?.structure.atoms.get(i as usize)?.residue);
    screen_annotations(&annotations.0, &view, |i| positions.get(i), residue, &targets)
}
