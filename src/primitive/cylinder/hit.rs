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
