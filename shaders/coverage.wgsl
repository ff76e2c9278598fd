// Coverage-based depth of field (Kottravel et al. 2015; docs/method.md "The shell and its
// opacity" and "Compositing"). Each atom at view depth z gets a circle of confusion
// c = coc_radius(z). Two passes:
// - core (fs_core): the disc d <= r - c where the whole lens sees the atom, opaque and
//   depth-writing, as the sharp pass draws it; an atom in focus (c <= SHARP_COC_RATIO r) is
//   all core, drawn exactly as the sharp pass draws it, and has no shell;
// - shell (SHELL, vs_shell + fs_shell; LENS_AVERAGED_SHADING when lit or occluded: the lens
//   average of the shading from the mean normal the footprint sees, lens_average.wgsl, with
//   FLAT_SHADING for a flat view's occlusion alone): the rest, out to
//   d = r + c, with opacity alpha(d) =
//   A(d; r, c) / (pi c^2) (optics.wgsl `disc_overlap_parts`), premultiplied and blended "over" back to front (atoms in
//   view-depth order from `draw_order`), depth-tested against the cores at the surface point
//   the pinhole ray hits, or beyond the radius at its closest approach (the silhouette).
// `d` is the closest approach of the pixel's pinhole ray to the atom centre, so that c -> 0
// gives back exactly the sharp sphere.
// The shell's fragment work takes one path, with no branch on the atom: a CPU rasterizer
// (lavapipe) runs every side of a branch under a mask, so the cost of each case would be paid
// by every fragment.
#import molfocus::atoms::{view, ImpostorVertex, ShadedFragment, view_sphere, clip_depth, impostor_vertex, culled_vertex, pixel_ray}
#import molfocus::sphere::sphere_entry
#import molfocus::shading::{shade, shade_averaged, half_vector_to, sky_visibility}
#import molfocus::optics::{coc_radius, disc_overlap_parts, PI, SHARP_COC_RATIO}
#import molfocus::focal_plane::with_focal_plane
#ifdef LENS_AVERAGED_SHADING
#import molfocus::lens_average::{LensFit, lens_fit, lens_mean_towards}
#endif

#ifdef SHELL
// Atom indices sorted back to front by view depth, for this view.
@group(2) @binding(0) var<storage, read> draw_order: array<u32>;
#endif

fn atom_coc(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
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
    // The quad bounds the core, d <= r - c, which is all that fs_core draws.
    let core = select(sphere.w - c, sphere.w, c <= SHARP_COC_RATIO * sphere.w);
    return impostor_vertex(atom, vertex_index, sphere, core);
}

#ifdef SHELL
@vertex
fn vs_shell(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = draw_order[instance];
    let sphere = view_sphere(atom);
    let c = atom_coc(sphere);
    if c <= SHARP_COC_RATIO * sphere.w {
        // In focus: all core.
        return culled_vertex(atom);
    }
    var out = impostor_vertex(atom, vertex_index, sphere, sphere.w + c);
#ifdef LENS_AVERAGED_SHADING
    out.half_vector = half_vector_to(-normalize(sphere.xyz));
    let fit = lens_fit(c / sphere.w);
    out.lens_fit_p = fit.p;
    out.lens_fit_pq = fit.pq;
    out.lens_fit_q = fit.q;
    out.lens_fit_range = fit.range;
#endif
    return out;
}
#endif

@fragment
fn fs_core(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = atom_coc(ray.sphere);
    // In focus, the whole sphere, as the sharp pass discards it.
    let core = select(r - c, r, c <= SHARP_COC_RATIO * r);
    if ray.approach.y > core {
        discard;
    }
    let hit = ray.dir * sphere_entry(ray.approach, r);
    // Cores are blurred by less than their radius: sharp shading is close to the lens
    // average there, and cores cover most pixels, so they skip the averaging.
    let shaded = shade(in.albedo, (hit - ray.sphere.xyz) / r, -ray.dir, view.shading, in.occlusion);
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
    // alpha = A / (pi c^2) (an atom in focus has no shell).
    let overlap = disc_overlap_parts(d, r, c);
    let alpha = min(overlap.x / (PI * c * c), 1.0);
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
    // The footprint's centre lies on the pixel ray at its closest approach to the atom, at
    // `offset` (length d) from the atom centre. The mean normal's part along the offset is the
    // overlap's centroid over r, d S / (A r), so it is offset S / (A r) as a vector; its part
    // towards the viewer comes from the fitted series (where the footprint holds the whole
    // atom, d + r <= c, the mean is (0, 2/3), the series' value at its start).
    let offset = ray.dir * ray.approach.x - ray.sphere.xyz;
    let fit = LensFit(in.lens_fit_p, in.lens_fit_pq, in.lens_fit_q, in.lens_fit_range);
    let towards = lens_mean_towards(d / r, fit);
    let mean = offset * (overlap.y / (max(overlap.x, 1.0e-30) * r)) - towards * ray.dir;
#ifdef FLAT_SHADING
    // Flat and occluded: the occlusion, linear in the normal, is exact at the mean normal.
    let color = albedo * sky_visibility(in.occlusion, mean);
#else
    let color = shade_averaged(albedo, mean, in.half_vector, view.shading, in.occlusion);
#endif
#else
    // Flat shading without occlusion: every point of the atom has its colour.
    let color = albedo;
#endif
    let overlaid = with_focal_plane(color, -point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), clip_depth(point));
}
#endif
