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
