//! The sphere kind: atoms and the cartoon's nodes, ray-cast sphere impostors
//! (`sphere.wgsl`, its passes' hooks `sphere_kind.wgsl`). Ambient occlusion takes the spheres
//! as its occluders and receivers (`occlusion`); lens-mask's occluders draw them.

use super::{KindHooks, KindInfo};

/// Its registration.
pub const KIND: KindInfo = KindInfo {
    name: "sphere",
    libraries: &[
        (0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a01, "sphere.wgsl", include_str!("sphere.wgsl")),
        (0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a11, "sphere_kind.wgsl", include_str!("sphere_kind.wgsl")),
    ],
    hooks: KindHooks { module: "molfocus::sphere_kind", prefix: "", types: "", constants: &[] },
    defs: &[],
    occludes: true,
};

/// A sphere's record, `primitives` in shaders/primitives.wgsl: centre (Å, world) and radius (Å).
pub type GpuSphere = glam::Vec4;

const _: () = assert!(size_of::<GpuSphere>() == 16);

/// Where the ray (origin, unit direction) enters the sphere in front of its origin (from
/// inside, where it leaves it): the distance along the ray. A hidden sphere (radius 0) is not
/// there to meet.
pub fn sphere_hit(origin: glam::Vec3, dir: glam::Vec3, centre: glam::Vec3, radius: f32) -> Option<f32> {
    let oc = centre - origin;
    let t = oc.dot(dir);
    let closest2 = oc.length_squared() - t * t;
    let half = (radius * radius - closest2).sqrt();
    (radius > 0.0 && closest2 <= radius * radius && t + half > 0.0).then_some(if t - half > 0.0 {
        t - half
    } else {
        t + half
    })
}
