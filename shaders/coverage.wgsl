// Coverage-based depth of field (Kottravel et al. 2015; dof-method.md "The shell and its
// opacity" and "Compositing"). Each atom at view depth z gets a circle of confusion
// c = coc_radius(z). Two passes:
// - core (fs_core): the disc d <= r - c where the whole lens sees the atom, opaque and
//   depth-writing, as the sharp pass draws it;
// - shell (SHELL, fs_shell): the rest, out to d = r + c, with opacity alpha(d) =
//   lens_coverage(d, r, c), premultiplied and blended "over" back to front (atoms in
//   view-depth order from `draw_order`), depth-tested against the cores at the surface point
//   the pinhole ray hits, or beyond the radius at its closest approach (the silhouette).
// `d` is the closest approach of the pixel's pinhole ray to the atom centre, so that c -> 0
// gives back exactly the sharp sphere.
#import molfocus::atoms::{view, ImpostorVertex, ShadedFragment, PixelRay, view_sphere, atom_albedo, clip_depth, impostor_vertex, culled_vertex, pixel_ray}
#import molfocus::sphere::sphere_entry
#import molfocus::shading::{shade, SHADING_FLAT}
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

// Lens samples that hit the atom see different points of it, and the colour a pixel gets is
// their average. Estimated with SHADE_SAMPLES points of a golden-angle spiral over the lens
// cone's cross-section (radius c around the pinhole ray, in the plane across the ray at its
// closest approach): each that falls on the atom's disc shades the sphere point in front of
// it. As c -> 0 every point is the pinhole ray's own, and this is the sharp shading.
const SHADE_SAMPLES: u32 = 16u;
const GOLDEN_ANGLE: f32 = 2.39996323;

fn lens_averaged_color(ray: PixelRay, c: f32, albedo: vec3<f32>) -> vec3<f32> {
    let centre = ray.sphere.xyz;
    let r = ray.sphere.w;
    let closest = ray.dir * ray.approach.x;
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(ray.dir.y) > 0.9);
    let u = normalize(cross(helper, ray.dir));
    let v = cross(ray.dir, u);
    var sum = vec3<f32>(0.0);
    var hits = 0.0;
    for (var k = 0u; k < SHADE_SAMPLES; k++) {
        let radius = c * sqrt((f32(k) + 0.5) / f32(SHADE_SAMPLES));
        let angle = f32(k) * GOLDEN_ANGLE;
        // Offset from the centre across the ray (closest - centre is already across it).
        let across = closest + (cos(angle) * u + sin(angle) * v) * radius - centre;
        let h2 = dot(across, across);
        if h2 < r * r {
            let normal = (across - ray.dir * sqrt(r * r - h2)) / r;
            sum += shade(albedo, normal, -ray.dir, view.shading);
            hits += 1.0;
        }
    }
    if hits == 0.0 {
        // The atom is seen by too few lens samples for the spiral to land on it: the point
        // nearest to the pinhole ray (its silhouette) stands for them.
        return shade(albedo, normalize(closest - centre), -ray.dir, view.shading);
    }
    return sum / hits;
}

fn fragment_color(ray: PixelRay, c: f32, atom: u32, sharp_normal: vec3<f32>) -> vec3<f32> {
    let albedo = atom_albedo(atom);
    if view.shading == SHADING_FLAT || c <= 0.0 {
        return shade(albedo, sharp_normal, -ray.dir, view.shading);
    }
    return lens_averaged_color(ray, c, albedo);
}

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
    let color = shade(atom_albedo(in.atom), (hit - ray.sphere.xyz) / r, -ray.dir, view.shading);
    return ShadedFragment(vec4<f32>(color, 1.0), clip_depth(hit));
}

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
    let color = fragment_color(ray, c, in.atom, normalize(point - ray.sphere.xyz));
    return ShadedFragment(vec4<f32>(color * alpha, alpha), clip_depth(point));
}
