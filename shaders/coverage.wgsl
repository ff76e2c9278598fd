// Coverage-based depth of field (Kottravel et al. 2015; dof-method.md "The shell and its
// opacity" and "Compositing"). Each atom at view depth z gets a circle of confusion
// c = coc_radius(z). Two passes:
// - core (fs_core): the disc d <= r - c where the whole lens sees the atom, opaque and
//   depth-writing, as the sharp pass draws it;
// - shell (SHELL, vs_shell + fs_shell; LENS_AVERAGED_SHADING when lit): the rest, out to d = r + c, with opacity alpha(d) =
//   lens_coverage(d, r, c), premultiplied and blended "over" back to front (atoms in
//   view-depth order from `draw_order`), depth-tested against the cores at the surface point
//   the pinhole ray hits, or beyond the radius at its closest approach (the silhouette).
// `d` is the closest approach of the pixel's pinhole ray to the atom centre, so that c -> 0
// gives back exactly the sharp sphere.
#import molfocus::atoms::{view, ImpostorVertex, ShadedFragment, view_sphere, clip_depth, impostor_vertex, culled_vertex, pixel_ray}
#import molfocus::sphere::sphere_entry
#import molfocus::shading::shade
#import molfocus::optics::{coc_radius, lens_coverage}
#import molfocus::focal_plane::with_focal_plane

#ifdef SHELL
// Atom indices sorted back to front by view depth, for this view.
@group(2) @binding(0) var<storage, read> draw_order: array<u32>;
#endif

fn atom_coc(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
}

// Lens samples that hit the atom see different points of it, and the colour a pixel gets is
// their average. Estimated with SHADE_SAMPLES points of a golden-angle spiral over a disc
// across the ray `dir` (centre `middle`, radius `spread`: the lens cone's cross-section for a
// pixel, or the atom's own disc): each point that falls on the atom shades the sphere point in
// front of it. Returns the colour sum and the number of points that fell on the atom.
const SHADE_SAMPLES: u32 = 16u;
const GOLDEN_ANGLE: f32 = 2.39996323;

fn shade_over_disc(dir: vec3<f32>, sphere: vec4<f32>, middle: vec3<f32>, spread: f32, albedo: vec3<f32>) -> vec4<f32> {
    let r = sphere.w;
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(dir.y) > 0.9);
    let u = normalize(cross(helper, dir));
    let v = cross(dir, u);
    var sum = vec4<f32>(0.0);
    for (var k = 0u; k < SHADE_SAMPLES; k++) {
        let radius = spread * sqrt((f32(k) + 0.5) / f32(SHADE_SAMPLES));
        let angle = f32(k) * GOLDEN_ANGLE;
        // Offset from the atom centre across the ray (middle - centre is across it already).
        let across = middle + (cos(angle) * u + sin(angle) * v) * radius - sphere.xyz;
        let h2 = dot(across, across);
        if h2 < r * r {
            let normal = (across - dir * sqrt(r * r - h2)) / r;
            sum += vec4<f32>(shade(albedo, normal, -dir, view.shading), 1.0);
        }
    }
    return sum;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = instance;
    let sphere = view_sphere(atom);
    let c = atom_coc(sphere);
    if c >= sphere.w {
        // Blurred past its own radius: no part of the atom is seen by the whole lens.
        return culled_vertex(atom);
    }
    return impostor_vertex(atom, vertex_index, sphere, sphere.w);
}

#ifdef SHELL
@vertex
fn vs_shell(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = draw_order[instance];
    let sphere = view_sphere(atom);
    var out = impostor_vertex(atom, vertex_index, sphere, sphere.w + atom_coc(sphere));
#ifdef LENS_AVERAGED_SHADING
    let disc = shade_over_disc(normalize(sphere.xyz), sphere, sphere.xyz, sphere.w, out.albedo);
    out.disc_average = disc.rgb / max(disc.a, 1.0);
#endif
    return out;
}
#endif

@fragment
fn fs_core(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = atom_coc(ray.sphere);
    if ray.approach.y > r - c {
        discard;
    }
    let hit = ray.dir * sphere_entry(ray.approach, r);
    // Cores are blurred by less than their radius: sharp shading is close to the lens
    // average there, and cores cover most pixels, so they skip the averaging.
    let shaded = shade(in.albedo, (hit - ray.sphere.xyz) / r, -ray.dir, view.shading);
    let color = with_focal_plane(shaded, -hit.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), clip_depth(hit));
}

#ifdef SHELL
@fragment
fn fs_shell(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = atom_coc(ray.sphere);
    let d = ray.approach.y;
    let alpha = lens_coverage(d, r, c);
    // The core pass drew d <= r - c from its own quad; the two quads interpolate the ray
    // slightly differently, so the shell starts a hair inside the core's edge: an overlap
    // blends invisibly where a gap would show what is behind.
    if (c < r && d < (r - c) - 1.0e-3 * r) || alpha < 1.0 / 1024.0 {
        discard;
    }
    // Depth is tested at the point nearest to the pinhole ray: its hit inside the radius,
    // beyond it the silhouette, which lies in the centre plane.
    var point: vec3<f32>;
    if d < r {
        point = ray.dir * sphere_entry(ray.approach, r);
    } else {
        point = ray.dir * ray.approach.x;
    }
    let albedo = in.albedo;
#ifdef LENS_AVERAGED_SHADING
    var color: vec3<f32>;
    if d + r <= c {
        color = in.disc_average;
    } else {
        let seen = shade_over_disc(ray.dir, ray.sphere, ray.dir * ray.approach.x, c, albedo);
        // Too few lens samples see the atom for the spiral to land on it: its silhouette point
        // stands for them.
        let silhouette = shade(albedo, normalize(point - ray.sphere.xyz), -ray.dir, view.shading);
        color = select(seen.rgb / max(seen.a, 1.0), silhouette, seen.a == 0.0);
    }
#else
    // Flat shading: every point of the atom has its colour.
    let color = albedo;
#endif
    let overlaid = with_focal_plane(color, -point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), clip_depth(point));
}
#endif
