//! The CPU's mirror of the surface's ray march (`surface_march` in surface.wgsl), for picking
//! and the tests.

use crate::surface::SurfaceField;
use glam::Vec3;

/// A march step is this fraction of the field's value (the trilinear interpolant of a distance
/// steepens a little across a cell's diagonal; at 1 it could step past a thin feature), ...
pub const STEP_SCALE: f32 = 0.6;
/// ... and at least this fraction of the grid spacing.
pub const MIN_STEP: f32 = 0.1;
/// Secant steps that refine a crossing.
pub const REFINE_STEPS: u32 = 3;

/// The ray (origin, unit direction)'s span (near, far) inside the grid's box, in front of the
/// origin.
pub fn grid_span(field: &SurfaceField, origin: Vec3, dir: Vec3) -> Option<(f32, f32)> {
    let high = field.origin + field.spacing * (Vec3::from(field.dims.map(|n| n as f32)) - 1.0);
    let inv = dir.recip();
    let (a, b) = ((field.origin - origin) * inv, (high - origin) * inv);
    let near = a.min(b).max_element().max(0.0);
    let far = a.max(b).min_element();
    (near < far).then_some((near, far))
}

/// Where the ray (origin, unit direction) first enters the surface in front of its origin, and
/// the atom (index of the field's input) whose accessible sphere is nearest there.
pub fn surface_hit(field: &SurfaceField, origin: Vec3, dir: Vec3) -> Option<(f32, u32)> {
    let (near, far) = grid_span(field, origin, dir)?;
    let value = |t: f32| field.at(origin + dir * t);
    let (mut t, mut f) = (near, value(near)?);
    let found = loop {
        if f < 0.0 {
            break t;
        }
        let next = (t + (STEP_SCALE * f).max(MIN_STEP * field.spacing)).min(far);
        let g = value(next)?;
        if g < 0.0 {
            // Secant steps between the last outside point and the first inside one.
            let (mut out, mut fo, mut inside, mut fi) = (t, f, next, g);
            for _ in 0..REFINE_STEPS {
                let m = out + (inside - out) * fo / (fo - fi);
                let fm = value(m)?;
                if fm < 0.0 {
                    (inside, fi) = (m, fm);
                } else {
                    (out, fo) = (m, fm);
                }
            }
            break out + (inside - out) * fo / (fo - fi);
        }
        if next >= far {
            return None;
        }
        (t, f) = (next, g);
    };
    Some((found, field.nearest_at(origin + dir * found)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn a_ray_meets_a_lone_atom_on_its_sphere() {
        let atom = Vec4::new(1.0, 2.0, -3.0, 1.7);
        let field = crate::surface::ses::solvent_excluded(&[atom], 1.4, 0.4).unwrap();
        for offset in [0.0, 0.8, 1.5] {
            let origin = Vec3::new(1.0 + offset, 2.0, 20.0);
            let (t, nearest) = surface_hit(&field, origin, Vec3::NEG_Z).unwrap();
            // On the sphere within a twentieth of the grid step, and its front.
            let off = (origin + Vec3::NEG_Z * t).distance(atom.truncate()) - 1.7;
            assert!(off.abs() < 0.02 && t < 23.0, "{offset}: {t} is {off} Å off");
            assert_eq!(nearest, 0);
        }
        assert!(surface_hit(&field, Vec3::new(3.0, 2.0, 20.0), Vec3::NEG_Z).is_none());
        assert!(surface_hit(&field, Vec3::new(1.0, 2.0, 20.0), Vec3::Z).is_none(), "behind the origin");
    }
}
