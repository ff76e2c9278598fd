// Coverage-based depth of field (Kottravel et al. 2015; dof-method.md "The shell and its
// opacity" and "Compositing"). Each atom at view depth z gets a circle of confusion
// c = coc_radius(z). Two passes:
// - core (fs_core): the disc d <= r - c where the whole lens sees the atom, opaque and
//   depth-writing, as the sharp pass draws it;
// - shell (SHELL, fs_shell): the rest, out to d = r + c, with opacity alpha(d) =
//   lens_coverage(d, r, c), premultiplied and blended "over" back to front (atoms in
//   view-depth order from `draw_order`), depth-tested against the cores at the atom's centre
//   plane.
// `d` is the closest approach of the pixel's pinhole ray to the atom centre, so that c -> 0
// gives back exactly the sharp sphere.
#import molfocus::atoms::{view, ImpostorVertex, view_sphere, atom_albedo, clip_depth, impostor_vertex, culled_vertex}
#import molfocus::sphere::{ray_closest_approach, sphere_entry}
#import molfocus::shading::shade
#import molfocus::optics::{coc_radius, lens_coverage}

#ifdef SHELL
// Atom indices sorted back to front by view depth, for this view.
@group(2) @binding(0) var<storage, read> draw_order: array<u32>;
#endif

fn atom_coc(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
#ifdef SHELL
    let atom = draw_order[instance];
    let sphere = view_sphere(atom);
    return impostor_vertex(atom, vertex_index, sphere, sphere.w + atom_coc(sphere));
#else
    let atom = instance;
    let sphere = view_sphere(atom);
    let c = atom_coc(sphere);
    if c >= sphere.w {
        // Blurred past its own radius: no part of the atom is seen by the whole lens.
        return culled_vertex(atom);
    }
    return impostor_vertex(atom, vertex_index, sphere, sphere.w);
#endif
}

struct CoreOutput {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_core(in: ImpostorVertex) -> CoreOutput {
    let sphere = view_sphere(in.atom);
    let c = atom_coc(sphere);
    let dir = normalize(in.view_position);
    let approach = ray_closest_approach(dir, sphere.xyz);
    if approach.y > sphere.w - c {
        discard;
    }
    let hit = dir * sphere_entry(approach, sphere.w);
    var out: CoreOutput;
    out.color = vec4<f32>(shade(atom_albedo(in.atom), (hit - sphere.xyz) / sphere.w, -dir, view.shading), 1.0);
    out.depth = clip_depth(hit);
    return out;
}

struct ShellOutput {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_shell(in: ImpostorVertex) -> ShellOutput {
    let sphere = view_sphere(in.atom);
    let r = sphere.w;
    let c = atom_coc(sphere);
    let dir = normalize(in.view_position);
    let approach = ray_closest_approach(dir, sphere.xyz);
    let d = approach.y;
    let alpha = lens_coverage(d, r, c);
    // The core pass drew d <= r - c from its own quad; the two quads interpolate the ray
    // slightly differently, so the shell starts a hair inside the core's edge: an overlap
    // blends invisibly where a gap would show what is behind.
    if (c < r && d < (r - c) - 1.0e-3 * r) || alpha < 1.0 / 1024.0 {
        discard;
    }
    // Lens samples that hit the atom see different points of it; the point nearest to the
    // pinhole ray stands for them: the ray's hit, or the silhouette beyond the radius.
    var normal: vec3<f32>;
    var point: vec3<f32>;
    if d < r {
        point = dir * sphere_entry(approach, r);
        normal = (point - sphere.xyz) / r;
    } else {
        // Beyond the radius the lens samples that see the atom see its silhouette, which
        // lies in the centre plane: the halo is tested at the ray's closest approach.
        point = dir * approach.x;
        normal = normalize(point - sphere.xyz);
    }
    let color = shade(atom_albedo(in.atom), normal, -dir, view.shading);
    var out: ShellOutput;
    out.color = vec4<f32>(color * alpha, alpha);
    out.depth = clip_depth(point);
    return out;
}
