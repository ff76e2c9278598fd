//! The ribbon kind: the cartoon's helices, strands and arrow heads, ray-cast flattened rounded
//! cones between two of the cartoon's nodes (`ribbon.wgsl`; its passes' hooks are the
//! segments', `../segment.wgsl`). A ribbon segment is shaded by its nodes' occlusion, each node
//! standing for the ribbon's bulk there in ambient occlusion (`CartoonNode::occluding_sphere`).

mod hit;
mod section;

pub use hit::ribbon_hit;
pub use section::RibbonSection;

use super::{KindHooks, KindInfo};

/// Its registration.
pub const KIND: KindInfo = KindInfo {
    name: "ribbon",
    libraries: &[(0x5d7a2d7e_7a8f_4a57_9d0a_1b1c8b0c4a0b, "ribbon.wgsl", include_str!("ribbon.wgsl"))],
    // The segments' hooks, told this kind by its id and shape.
    hooks: KindHooks { module: "molfocus::segment", prefix: "segment_", types: "Segment", constants: &["ID", "true"] },
    defs: &["SEGMENTS"],
    occludes: false,
};

/// A ribbon segment as the cartoon builds it: its two nodes (primitives of the sphere kind, by
/// index), its radius (half its width, Å) and its section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RibbonSegment {
    /// Its nodes' spheres.
    pub nodes: [u32; 2],
    /// Half its width, Å (its nodes' spheres give it at each end).
    pub radius: f32,
    /// Its section.
    pub section: RibbonSection,
}
