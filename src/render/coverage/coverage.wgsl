// Coverage-based depth of field (Kottravel et al. 2015; docs/method.md "The shell and its
// opacity" and "Compositing"). Each primitive at view depth z gets a circle of confusion
// c = coc_radius(z). Two passes, each a hook of every kind (molfocus::kinds):
// - core (vs_core + fs_core, one draw per kind): where the whole lens sees the primitive,
//   opaque and depth-writing, as the sharp pass draws it; a primitive in focus is all core,
//   drawn exactly as the sharp pass draws it, and has no shell;
// - shell (SHELL, vs_shell + fs_shell; LENS_AVERAGED_SHADING when lit or occluded: the lens
//   average of the shading from the mean normal the footprint sees, lens_average.wgsl, with
//   FLAT_SHADING for a flat view's occlusion alone): the rest, out to c past its silhouette,
//   with the opacity of the lens's coverage, premultiplied and blended "over" back to front
//   (every kind's primitives in one view-depth order from `draw_order`), depth-tested against
//   the cores where the lens rays it stops pass on average (docs/method.md "Depth of a blurred
//   atom").
// The shell's fragment work takes one path per kind, with no branch on the primitive: a CPU
// rasterizer (lavapipe) runs every side of a branch under a mask, so the cost of each case
// would be paid by every fragment.
#import molfocus::primitives::{ImpostorVertex, ShadedFragment}
#import molfocus::kinds::{core_vertex, core_fragment}
#ifdef SHELL
#import molfocus::kinds::{shell_vertex, shell_fragment}

// Entries sorted back to front by view depth, for this view.
@group(2) @binding(0) var<storage, read> draw_order: array<u32>;
#endif

@vertex
fn vs_core(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) primitive: u32) -> ImpostorVertex {
    return core_vertex(primitive, vertex_index);
}

@fragment
fn fs_core(in: ImpostorVertex) -> ShadedFragment {
    return core_fragment(in);
}

#ifdef SHELL
@vertex
fn vs_shell(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    return shell_vertex(draw_order[instance], vertex_index);
}

@fragment
fn fs_shell(in: ImpostorVertex) -> ShadedFragment {
    return shell_fragment(in);
}
#endif
