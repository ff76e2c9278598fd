//! The ribbon segment as picking ray-casts it, on the CPU: what ribbon.wgsl decides on the GPU.

use super::RibbonSection;
use glam::Vec3;

/// Where the ray (origin, unit direction) enters the ribbon segment a-b of half-widths `radii`
/// at its ends with `section`, in front of its origin: the distance along the ray and the axial
/// fraction there (below 0 or past 1 on its ends). As ribbon.wgsl `ribbon_entry` finds
/// it: for the ray stretched by 1/s along the thin axis and the axis (at the same t), the
/// nearest entry into the rounded cone of the ends' spheres (Quilez), an arrow head's base cut
/// flat.
pub fn ribbon_hit(
    origin: Vec3,
    dir: Vec3,
    a: Vec3,
    b: Vec3,
    radii: [f32; 2],
    section: RibbonSection,
) -> Option<(f32, f32)> {
    let (length, axis) = ((b - a).length(), (b - a).normalize_or_zero());
    if length <= 0.0 {
        return None;
    }
    let normal = (section.normal - axis * section.normal.dot(axis)).normalize_or_zero();
    let k = 1.0 / section.thinness - 1.0;
    let stretch = |v: Vec3| v + (normal * v.dot(normal) + axis * v.dot(axis)) * k;
    let t0 = (a - origin).dot(dir);
    let o = stretch(origin + dir * t0 - a);
    let stretched = stretch(dir);
    let (scale, d) = (stretched.length(), stretched.normalize_or_zero());
    let ba = axis * (length / section.thinness);
    let ob = o - ba;
    let [ra, rb] = radii;
    let rr = ra - rb;
    let (m0, m1, m2, m3) = (ba.dot(ba), ba.dot(o), ba.dot(d), d.dot(o));
    let (m5, m6, m7) = (o.dot(o), ob.dot(d), ob.dot(ob));
    let d2 = m0 - rr * rr;
    let (k2, k1) = (d2 - m2 * m2, d2 * m3 - m1 * m2 + m2 * rr * ra);
    let k0 = d2 * m5 - m1 * m1 + m1 * rr * ra * 2.0 - m0 * ra * ra;
    let h = k1 * k1 - k0 * k2;
    let body = (h >= 0.0 && k2 > 1e-12 * m0)
        .then(|| (-h.sqrt() - k1) / k2)
        .filter(|u| (0.0..d2).contains(&(m1 - ra * rr + u * m2)));
    let h1 = m3 * m3 - m5 + ra * ra;
    let cap_a = (h1 >= 0.0).then(|| -m3 - h1.sqrt()).filter(|u| !section.flat_start || (o + d * *u).dot(axis) >= 0.0);
    let h2 = m6 * m6 - m7 + rb * rb;
    let cap_b = (h2 >= 0.0).then(|| -m6 - h2.sqrt());
    let face = section.flat_start.then(|| {
        let e = d.dot(axis);
        -o.dot(axis) / if e.abs() > 1e-6 { e } else { 1e-6 }
    });
    let face = face.filter(|u| (o + d * *u).length_squared() <= ra * ra);
    let u = [body, cap_a, cap_b, face].into_iter().flatten().min_by(f32::total_cmp)?;
    let world = t0 + u / scale;
    (world > 0.0).then(|| (world, (origin + dir * world - a).dot(axis) / length))
}

#[cfg(test)]
mod tests {
    use super::*;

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
