//! The cylinder as picking ray-casts it, on the CPU: what cylinder.wgsl decides on the GPU.

use glam::Vec3;

/// Where the ray (origin, unit direction) enters the cylinder of `radius` around the segment
/// a-b, in front of its origin: the distance along the ray and the axial fraction there (0 at
/// a, 1 at b). The flat ends are not surfaces (the atoms' spheres cover them). The ray's
/// closest approach to the axis (the common perpendicular of the two lines) as in
/// cylinder.wgsl `ray_axis_approach`.
pub fn cylinder_hit(origin: Vec3, dir: Vec3, a: Vec3, b: Vec3, radius: f32) -> Option<(f32, f32)> {
    let (length, axis) = ((b - a).length(), (b - a).normalize_or_zero());
    let a = a - origin;
    let e = dir.dot(axis);
    let sin2 = (1.0 - e * e).max(1e-12);
    let (da, ua) = (dir.dot(a), axis.dot(a));
    let (t, s) = ((da - e * ua) / sin2, (e * da - ua) / sin2);
    let distance = (dir * t - (a + axis * s)).length();
    if length <= 0.0 || distance > radius {
        return None;
    }
    let offset = ((radius * radius - distance * distance) / sin2).sqrt();
    // The entry, or from inside the cylinder its exit.
    let t = if t - offset > 0.0 { t - offset } else { t + offset };
    let along = (dir * t - a).dot(axis);
    (t > 0.0 && (0.0..=length).contains(&along)).then_some((t, along / length))
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
