//! The scene as rays see it: exact ray-sphere, ray-cylinder and ray-ribbon intersection with
//! the atoms, bonds and cartoon as drawn, the nearest hit winning, no mesh colliders. A bond
//! answers with the atom of the half it was hit on, the cartoon with the trace atom (CA, P)
//! of the residue it was hit on. Picking asks it what is under the pointer; labels, whether
//! their anchor is hidden.

use super::{AtomIndex, AtomPosition, AtomRadius, CartoonShape, DrawnBonds, MoleculeEntities};
use crate::primitive::cylinder::cylinder_hit;
use crate::primitive::ribbon::ribbon_hit;
use bevy::prelude::*;

/// The nearest sphere the ray (origin, unit direction) enters in front of its origin, as its
/// key and the distance along the ray.
pub fn nearest_hit<K>(origin: Vec3, dir: Vec3, spheres: impl Iterator<Item = (K, Vec3, f32)>) -> Option<(K, f32)> {
    spheres
        .filter_map(|(key, centre, radius)| {
            let oc = centre - origin;
            let t = oc.dot(dir);
            let closest2 = oc.length_squared() - t * t;
            let half = (radius * radius - closest2).sqrt();
            // A hidden atom (radius 0) is not there to pick.
            (radius > 0.0 && closest2 <= radius * radius && t + half > 0.0)
                .then_some((key, if t - half > 0.0 { t - half } else { t + half }))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

type AtomSpheres<'w, 's> = Query<'w, 's, (&'static AtomIndex, &'static AtomPosition, &'static AtomRadius)>;

/// The atoms, the bonds drawn between them and the cartoon, as picking sees them.
#[derive(bevy::ecs::system::SystemParam)]
pub struct PickTargets<'w, 's> {
    atoms: AtomSpheres<'w, 's>,
    bonds: Res<'w, DrawnBonds>,
    cartoon: Res<'w, CartoonShape>,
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
        sphere.into_iter().chain(bond).min_by(|x, y| x.1.total_cmp(&y.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitive::ribbon::RibbonSection;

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

    #[test]
    fn a_ray_meets_a_bond_on_its_side_and_not_past_its_ends() {
        // A bond along x at depth 10, radius 0.5; rays from the origin.
        let (a, b) = (Vec3::new(-1.0, 0.0, -10.0), Vec3::new(3.0, 0.0, -10.0));
        let (t, along) = cylinder_hit(Vec3::ZERO, Vec3::NEG_Z, a, b, 0.5).unwrap();
        assert!((t - 9.5).abs() < 1e-5 && (along - 0.25).abs() < 1e-6, "{t} {along}");
        // Tilted rays: the entry lies on the surface, 0.5 from the axis.
        for dir in [Vec3::new(0.2, 0.03, -1.0), Vec3::new(-0.05, -0.04, -1.0)] {
            let dir = dir.normalize();
            let (t, along) = cylinder_hit(Vec3::ZERO, dir, a, b, 0.5).unwrap();
            let p = dir * t;
            let on_axis = a + (b - a) * along;
            assert!(((p - on_axis).length() - 0.5).abs() < 1e-4 && (p - on_axis).dot(b - a).abs() < 1e-4);
        }
        assert!(cylinder_hit(Vec3::ZERO, Vec3::new(0.5, 0.0, -1.0).normalize(), a, b, 0.5).is_none(), "past b");
        assert!(cylinder_hit(Vec3::ZERO, Vec3::new(0.0, 0.07, -1.0).normalize(), a, b, 0.5).is_none(), "above it");
        assert!(cylinder_hit(Vec3::ZERO, Vec3::Z, a, b, 0.5).is_none(), "behind the eye");
    }

    #[test]
    fn a_ray_meets_a_ribbon_on_its_faces_edges_ends_and_arrow_base() {
        // A ribbon along x from 0 to 4, 2 Å wide across y, 0.4 Å thick along z.
        let (a, b) = (Vec3::ZERO, Vec3::new(4.0, 0.0, 0.0));
        let flat = |flat_start| RibbonSection { normal: Vec3::Z, thinness: 0.2, flat_start, joins: [false; 2] };
        let hit = |origin: Vec3, dir: Vec3, radii, flat_start| {
            ribbon_hit(origin, dir.normalize(), a, b, radii, flat(flat_start))
        };
        let (t, along) = hit(Vec3::new(1.0, 0.5, 10.0), Vec3::NEG_Z, [1.0, 1.0], false).unwrap();
        // The face at x = 1, y = 0.5: the ellipse's half-thickness 0.2 sqrt(1 - 0.25).
        assert!((t - (10.0 - 0.2 * 0.75f32.sqrt())).abs() < 1e-4 && (along - 0.25).abs() < 1e-5, "{t} {along}");
        // Edge-on, from +y: the edge at y = 1; past the width, nothing.
        let (t, _) = hit(Vec3::new(2.0, 10.0, 0.0), Vec3::NEG_Y, [1.0, 1.0], false).unwrap();
        assert!((t - 9.0).abs() < 1e-4, "{t}");
        assert!(hit(Vec3::new(2.0, 1.05, 10.0), Vec3::NEG_Z, [1.0, 1.0], false).is_none());
        assert!(hit(Vec3::new(2.0, 0.0, 10.0), Vec3::Z, [1.0, 1.0], false).is_none(), "behind the origin");
        // End-on: a half ellipsoid reaching the half-thickness past the end, or a flat face.
        let (t, along) = hit(Vec3::new(-10.0, 0.0, 0.0), Vec3::X, [1.0, 1.0], false).unwrap();
        assert!((t - 9.8).abs() < 1e-4 && along < 0.0, "{t} {along}");
        let (t, _) = hit(Vec3::new(-10.0, 0.3, 0.05), Vec3::X, [1.0, 1.0], true).unwrap();
        assert!((t - 10.0).abs() < 1e-4, "the flat base at x = 0: {t}");
        // An arrow head tapering from 1.8 to 0.25: at its middle it is 1.025 wide each side.
        let arrow = [1.8, 0.25];
        // The face is where the rounded cone of the ends' spheres, in the space stretched by
        // 1/0.2 along the normal and the axis, passes: the cone's tangent line, sin φ =
        // (1.8 − 0.25) / (4 / 0.2), puts its radius at stretched u = x / 0.2 at
        // ρ = (1.8 − u sin φ) / cos φ, and the face 0.2 √(ρ² − y²) above the middle plane.
        let sin = (1.8f32 - 0.25) / 20.0;
        let face = |x: f32, y: f32| {
            let rho = (1.8 - x / 0.2 * sin) / (1.0 - sin * sin).sqrt();
            0.2 * (rho * rho - y * y).sqrt()
        };
        for (x, y) in [(2.0, 1.0), (0.5, 1.5), (3.0, 0.3)] {
            let (t, along) = hit(Vec3::new(x, y, 10.0), Vec3::NEG_Z, arrow, true).unwrap();
            assert!((t - (10.0 - face(x, y))).abs() < 1e-4 && (along - x / 4.0).abs() < 1e-5, "{t} at {x}, {y}");
        }
        assert!(hit(Vec3::new(2.0, 1.06, 10.0), Vec3::NEG_Z, arrow, true).is_none());
        assert!(hit(Vec3::new(-0.01, 1.0, 10.0), Vec3::NEG_Z, arrow, true).is_none(), "before the base");
    }
}
