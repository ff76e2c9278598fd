// The sharp impostor pass: every atom is one instance of a 4-vertex quad that bounds its
// sphere's perspective silhouette (molfocus::atoms); the fragment shader ray-casts the
// sphere, writes the exact reverse-Z depth of the hit (clip.z / clip.w from the view's own
// projection, so spheres intersect each other and Bevy meshes correctly) and shades it.
// The accumulation reference draws this same pass once per lens sample.
#import molfocus::atoms::{view, ImpostorVertex, view_sphere, atom_albedo, clip_depth, impostor_vertex}
#import molfocus::sphere::{ray_closest_approach, sphere_entry}
#import molfocus::shading::shade

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) atom: u32) -> ImpostorVertex {
    let sphere = view_sphere(atom);
    return impostor_vertex(atom, vertex_index, sphere, sphere.w);
}

struct FragmentOutput {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: ImpostorVertex) -> FragmentOutput {
    let sphere = view_sphere(in.atom);
    let dir = normalize(in.view_position);
    let approach = ray_closest_approach(dir, sphere.xyz);
    if approach.y > sphere.w {
        discard;
    }
    let hit = dir * sphere_entry(approach, sphere.w);
    let normal = (hit - sphere.xyz) / sphere.w;
    var out: FragmentOutput;
    out.color = vec4<f32>(shade(atom_albedo(in.atom), normal, -dir, view.shading), 1.0);
    out.depth = clip_depth(hit);
    return out;
}
