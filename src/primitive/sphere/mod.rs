//! The sphere kind: atoms and the cartoon's nodes, ray-cast sphere impostors
//! (`sphere.wgsl`, its passes' hooks `sphere_kind.wgsl`).

use super::KindInfo;
use bevy::asset::uuid_handle;

/// Its registration.
pub const KIND: KindInfo = KindInfo {
    name: "sphere",
    libraries: &[
        (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a01"), "sphere.wgsl", include_str!("sphere.wgsl")),
        (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a11"), "sphere_kind.wgsl", include_str!("sphere_kind.wgsl")),
    ],
    defs: &[],
    occludes: true,
};

/// A sphere's record, `primitives` in shaders/primitives.wgsl: centre (Å, world) and radius (Å).
pub type GpuSphere = bevy::math::Vec4;

const _: () = assert!(size_of::<GpuSphere>() == 16);
