// The cylinder kind (bonds, the cartoon's tube): what every pass asks of a primitive
// (src/primitive/dispatch.rs lists the hooks; molfocus::kinds calls them), for cylinders. Its
// ray cast is molfocus::cylinder, what it shares with the ribbon molfocus::segment.
#define_import_path molfocus::cylinder_kind

#import molfocus::primitives::{ImpostorVertex, ShadedFragment, culled_vertex, kind_entry}
#import molfocus::segment::{SegmentRayShape, SegmentLook, segment_sharp_vertex, segment_sharp_fragment, segment_core_fragment, segment_shell_vertex, segment_shell_fragment, segment_build_vertex, segment_lens_box, segment_lens_sees, segment_ray_bound, segment_ray_shape, segment_sample_depth, segment_sample_look, segment_sample_colour}

// This kind's id (`Kind::Cylinder`), and whether it is the ribbon.
const KIND: u32 = #{KIND_CYLINDER_ID}u;
const RIBBON: bool = false;

fn sharp_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return segment_sharp_vertex(primitive, vertex_index, KIND, RIBBON);
}

fn sharp_fragment(in: ImpostorVertex) -> ShadedFragment {
    return segment_sharp_fragment(in, RIBBON);
}

fn core_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return segment_sharp_vertex(primitive, vertex_index, KIND, RIBBON);
}

fn core_fragment(in: ImpostorVertex) -> ShadedFragment {
    return segment_core_fragment(in, RIBBON);
}

fn shell_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return segment_shell_vertex(primitive, vertex_index, KIND, RIBBON);
}

fn shell_fragment(in: ImpostorVertex) -> ShadedFragment {
    return segment_shell_fragment(in, RIBBON);
}

fn build_vertex(primitive: u32, vertex_index: u32, jitter_per_depth: f32) -> ImpostorVertex {
    return segment_build_vertex(primitive, vertex_index, jitter_per_depth, KIND, RIBBON);
}

// No lens sample is sure to enter a segment: it occludes nothing.
fn occluder_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return culled_vertex(kind_entry(primitive, KIND));
}

fn lens_box(in: ImpostorVertex, q: vec3<f32>, stray: f32) -> vec4<f32> {
    return segment_lens_box(in, q, stray);
}

// Nothing to prepare: each sample's ray is tested on its own.
struct LensTest {
    none: u32,
}

fn lens_test(in: ImpostorVertex, q: vec3<f32>) -> LensTest {
    return LensTest(0u);
}

fn lens_sees(in: ImpostorVertex, test: LensTest, q_k: vec3<f32>, lens_point: vec2<f32>, jittered: bool) -> bool {
    return segment_lens_sees(in, q_k, lens_point, RIBBON);
}

// A fragment that found lens-mask's pool spent: its first half's colour, unshaded (the one
// degradation, rare).
fn lost_colour(in: ImpostorVertex) -> vec3<f32> {
    return in.albedo;
}

fn ray_bound(primitive: u32) -> vec4<f32> {
    return segment_ray_bound(primitive, RIBBON);
}

struct Shape {
    segment: SegmentRayShape,
}

fn ray_shape(primitive: u32, bound: vec4<f32>) -> Shape {
    return Shape(segment_ray_shape(primitive, RIBBON));
}

fn sample_depth(primitive: u32, shape: Shape, origin: vec3<f32>, dir: vec3<f32>) -> f32 {
    return segment_sample_depth(shape.segment, origin, dir, RIBBON);
}

fn shape_bias(primitive: u32, shape: Shape) -> f32 {
    return shape.segment.bias;
}

struct Look {
    segment: SegmentLook,
}

fn sample_look(primitive: u32) -> Look {
    return Look(segment_sample_look(primitive, RIBBON));
}

fn sample_colour(primitive: u32, look: Look, origin: vec3<f32>, dir: vec3<f32>, depth: f32) -> vec3<f32> {
    return segment_sample_colour(look.segment, origin, dir, depth, RIBBON);
}
