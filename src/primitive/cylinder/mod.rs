//! The cylinder kind: bonds and the cartoon's tube, ray-cast cylinders between two spheres
//! (`cylinder.wgsl`; its passes' hooks are the segments', `../segment.wgsl`). A cylinder is
//! shaded by the occlusion of its two spheres, half each, and occludes nothing itself.

mod hit;

pub use hit::cylinder_hit;

use super::{KindHooks, KindInfo};

/// Its registration.
pub const KIND: KindInfo = KindInfo {
    name: "cylinder",
    libraries: &[(0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a09, "cylinder.wgsl", include_str!("cylinder.wgsl"))],
    // The segments' hooks, told this kind by its id and shape.
    hooks: KindHooks { module: "molfocus::segment", prefix: "segment_", types: "Segment", constants: &["ID", "false"] },
    defs: &["SEGMENTS"],
    occludes: false,
};

/// A cylinder as a representation draws it (a bond, a piece of the cartoon's tube): the two
/// spheres it joins (by index: atoms, or the cartoon's nodes after them) and its radius, Å.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawnBond {
    /// Its two spheres.
    pub atoms: [u32; 2],
    /// Its radius, Å.
    pub radius: f32,
}
