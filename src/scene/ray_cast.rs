//! The scene as rays see it: exact ray-sphere, ray-cylinder and ray-ribbon intersection with
//! the atoms, bonds and cartoon as drawn, and the surfaces' own ray march, the nearest hit
//! winning, no mesh colliders. A bond answers with the atom of the half it was hit on, the
//! cartoon with the trace atom (CA, P) of the residue it was hit on, a surface with the atom
//! nearest the point hit. Picking asks it what is under the pointer; labels, whether
//! their anchor is hidden.

use super::{AtomIndex, AtomPosition, AtomRadius, CartoonShape, DrawnBonds, MoleculeEntities, SurfaceShape};
use crate::primitive::cylinder::cylinder_hit;
use crate::primitive::ribbon::ribbon_hit;
use crate::primitive::sphere::sphere_hit;
use crate::primitive::surface::surface_hit;
use bevy::prelude::*;

/// The nearest sphere the ray (origin, unit direction) enters in front of its origin, as its
/// key and the distance along the ray.
pub fn nearest_hit<K>(origin: Vec3, dir: Vec3, spheres: impl Iterator<Item = (K, Vec3, f32)>) -> Option<(K, f32)> {
    spheres
        .filter_map(|(key, centre, radius)| Some((key, sphere_hit(origin, dir, centre, radius)?)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

type AtomSpheres<'w, 's> = Query<'w, 's, (&'static AtomIndex, &'static AtomPosition, &'static AtomRadius)>;

/// The atoms, the bonds drawn between them and the cartoon, as picking sees them.
#[derive(bevy::ecs::system::SystemParam)]
pub struct PickTargets<'w, 's> {
    atoms: AtomSpheres<'w, 's>,
    bonds: Res<'w, DrawnBonds>,
    cartoon: Res<'w, CartoonShape>,
    surfaces: Res<'w, SurfaceShape>,
    entities: Res<'w, MoleculeEntities>,
}

impl PickTargets<'_, '_> {
    /// The atom the pixel's ray hits first through this camera (on its sphere, or on its half
    /// of a bond), and the hit point.
    pub fn atom_at(&self, camera: &Camera, transform: &GlobalTransform, pixel: Vec2) -> Option<(u32, Vec3)> {
        let ray = camera.viewport_to_world(transform, pixel).ok()?;
        let (origin, dir) = (ray.origin, *ray.direction);
        let (atom, t) = self.first_hit(origin, dir)?;
        Some((atom, origin + dir * t))
    }

    /// The atom the ray (origin, unit direction) hits first, and the distance along the ray.
    pub fn first_hit(&self, origin: Vec3, dir: Vec3) -> Option<(u32, f32)> {
        let nodes = &self.cartoon.cartoon.nodes;
        let spheres = self.atoms.iter().map(|(i, p, r)| (i.0, p.0, r.0));
        let sphere = nearest_hit(origin, dir, spheres.chain(nodes.iter().map(|n| (n.atom, n.position, n.radius))));
        // Primitive `k` past the atoms is cartoon node `k - atoms`, as the GPU numbers them.
        let atoms = self.entities.atoms.len();
        // A bond's end: its atom (a node's residue's), position and, for a node, half-width.
        let end = |i: u32| -> Option<(u32, Vec3, f32)> {
            match (i as usize).checked_sub(atoms) {
                Some(k) => nodes.get(k).map(|n| (n.atom, n.position, n.section.half_width)),
                None => Some((i, self.atoms.get(*self.entities.atoms.get(i as usize)?).ok()?.1.0, 0.0)),
            }
        };
        // The half hit answers with its end's atom.
        let half = |[(a, _, _), (b, _, _)]: [(u32, Vec3, f32); 2], (t, along): (f32, f32)| {
            (if along < 0.5 { a } else { b }, t)
        };
        let cylinders = self.bonds.0.iter().chain(&self.cartoon.tube).filter_map(|bond| {
            let ends = [end(bond.atoms[0])?, end(bond.atoms[1])?];
            Some(half(ends, cylinder_hit(origin, dir, ends[0].1, ends[1].1, bond.radius)?))
        });
        let ribbons = self.cartoon.ribbons.iter().filter_map(|segment| {
            let ends = [end(segment.nodes[0])?, end(segment.nodes[1])?];
            let radii = [ends[0].2, ends[1].2];
            Some(half(ends, ribbon_hit(origin, dir, ends[0].1, ends[1].1, radii, segment.section)?))
        });
        let bond = cylinders.chain(ribbons).min_by(|x, y| x.1.total_cmp(&y.1));
        let surface = self.surfaces.surfaces.iter().filter_map(|s| {
            let (t, nearest) = surface_hit(&s.field, origin, dir)?;
            Some((*s.atoms.get(nearest as usize)?, t))
        });
        sphere.into_iter().chain(bond).chain(surface).min_by(|x, y| x.1.total_cmp(&y.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_atom_wins() {
        let spheres = [
            ('a', Vec3::new(0.0, 0.0, -20.0), 1.5),
            ('b', Vec3::new(0.2, 0.0, -10.0), 1.5),
            ('c', Vec3::new(5.0, 0.0, -5.0), 1.0),
        ];
        let (key, t) = nearest_hit(Vec3::ZERO, Vec3::NEG_Z, spheres.into_iter()).unwrap();
        assert_eq!(key, 'b');
        assert!((t - (10.0 - (1.5f32 * 1.5 - 0.04).sqrt())).abs() < 1e-4);
        assert!(nearest_hit(Vec3::ZERO, Vec3::Z, spheres.into_iter()).is_none(), "behind the eye");
        assert!(nearest_hit(Vec3::ZERO, Vec3::X, spheres.into_iter()).is_none());
        // From inside a sphere, its far wall is what the ray meets.
        let (key, t) = nearest_hit(Vec3::new(0.0, 0.0, -20.0), Vec3::NEG_Z, spheres.into_iter()).unwrap();
        assert_eq!((key, t), ('a', 1.5));
    }
}
