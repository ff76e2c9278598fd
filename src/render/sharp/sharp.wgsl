// The sharp pass: every primitive is one instance of a 4-vertex quad that bounds its
// silhouette, one draw per kind (its own pipeline, so the dispatch of molfocus::kinds costs
// nothing); its kind's fragment hook ray-casts it, writes the exact reverse-Z depth of the hit
// (clip.z / clip.w from the view's own projection, so primitives intersect each other and Bevy
// meshes correctly) and shades it. The accumulation reference draws this same pass once per
// lens sample.
#import molfocus::primitives::{ImpostorVertex, ShadedFragment}
#import molfocus::kinds::{sharp_vertex, sharp_fragment}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) primitive: u32) -> ImpostorVertex {
    return sharp_vertex(primitive, vertex_index);
}

@fragment
fn fs_main(in: ImpostorVertex) -> ShadedFragment {
    return sharp_fragment(in);
}
