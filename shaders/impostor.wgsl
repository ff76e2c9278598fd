// The sharp impostor pass: every atom is one instance of a 4-vertex quad that bounds its
// sphere's perspective silhouette (molfocus::sphere); the fragment shader ray-casts the
// sphere, writes the exact reverse-Z depth of the hit (clip.z / clip.w from the view's own
// projection, so spheres intersect each other and Bevy meshes correctly) and shades it.
#import molfocus::sphere::{quad_corner, sphere_quad_vertex, ray_closest_approach, sphere_entry}
#import molfocus::shading::{unpack_srgb8, shade}

// Keep in sync with `GpuViewParams` in src/render/gpu_types.rs.
struct ViewParams {
    clip_from_view: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    shading: u32,
}

// The camera of the view being drawn (a dynamic offset per view).
@group(0) @binding(0) var<uniform> view: ViewParams;
// Per atom: centre in Å (world) in xyz, radius in Å in w.
@group(1) @binding(0) var<storage, read> atom_spheres: array<vec4<f32>>;
// Per atom: sRGB colour bytes r, g, b, a packed into one u32.
@group(1) @binding(1) var<storage, read> atom_colors: array<u32>;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    // View-space point of the quad: the pinhole ray through this fragment.
    @location(0) view_position: vec3<f32>,
    // Few interpolants on purpose: the fragment stage fetches the atom itself, which keeps
    // per-triangle setup data (host memory on software rasterisers) small.
    @location(1) @interpolate(flat) atom: u32,
}

fn view_centre(sphere: vec4<f32>) -> vec3<f32> {
    return (view.view_from_world * vec4<f32>(sphere.xyz, 1.0)).xyz;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) atom: u32) -> VertexOutput {
    let sphere = atom_spheres[atom];
    let centre = view_centre(sphere);
    let radius = sphere.w;
    var out: VertexOutput;
    out.atom = atom;
    // A sphere around the eye or reaching behind it has no silhouette quad in front of the eye:
    // a degenerate quad.
    if dot(centre, centre) <= radius * radius * 1.0001 || centre.z > -radius {
        out.clip_position = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        out.view_position = vec3<f32>(0.0, 0.0, -1.0);
        return out;
    }
    let p = sphere_quad_vertex(centre, radius, quad_corner(vertex_index));
    out.view_position = p;
    out.clip_position = view.clip_from_view * vec4<f32>(p, 1.0);
    return out;
}

struct FragmentOutput {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: VertexOutput) -> FragmentOutput {
    let sphere = atom_spheres[in.atom];
    let centre = view_centre(sphere);
    let radius = sphere.w;
    let dir = normalize(in.view_position);
    let approach = ray_closest_approach(dir, centre);
    if approach.y > radius {
        discard;
    }
    let hit = dir * sphere_entry(approach, radius);
    let normal = (hit - centre) / radius;
    let clip = view.clip_from_view * vec4<f32>(hit, 1.0);
    var out: FragmentOutput;
    let albedo = unpack_srgb8(atom_colors[in.atom]).rgb;
    out.color = vec4<f32>(shade(albedo, normal, -dir, view.shading), 1.0);
    out.depth = clip.z / clip.w;
    return out;
}
