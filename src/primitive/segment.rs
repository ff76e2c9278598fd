//! The record the two segment kinds (cylinder, ribbon) share on the GPU.

use super::cylinder::DrawnBond;
use super::ribbon::RibbonSegment;

/// Per segment, `primitives` in shaders/primitives.wgsl (`segment_record` in segment.wgsl): the
/// two spheres it joins (indices of the sphere buffers), its radius, Å, and a ribbon's section
/// ([`super::ribbon::RibbonSection::pack`]; 0 for a cylinder).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuSegment {
    /// The spheres it joins.
    pub spheres: [u32; 2],
    /// Its radius, Å: a ribbon's half-width.
    pub radius: f32,
    /// A ribbon's packed section; 0 for a cylinder.
    pub section: u32,
}

impl GpuSegment {
    /// A cylinder's record.
    pub fn cylinder(bond: &DrawnBond) -> GpuSegment {
        GpuSegment { spheres: bond.atoms, radius: bond.radius, section: 0 }
    }

    /// A ribbon segment's record.
    pub fn ribbon(segment: &RibbonSegment) -> GpuSegment {
        GpuSegment { spheres: segment.nodes, radius: segment.radius, section: segment.section.pack() }
    }
}

// Segments share the spheres' buffer, one vec4 each.
const _: () = assert!(size_of::<GpuSegment>() == size_of::<super::sphere::GpuSphere>());
