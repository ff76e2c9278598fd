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
//   view-depth order from `draw_order`), depth-tested against the cores at the sphere's depth
//   where the lens rays it stops pass on average (docs/method.md "Depth of a blurred atom").
// `d` is the closest approach of the pixel's pinhole ray to the atom centre, so that c -> 0
// gives back exactly the sharp sphere.
// The shell's fragment work takes one path, with no branch on the atom: a CPU rasterizer
// (lavapipe) runs every side of a branch under a mask, so the cost of each case would be paid
// by every fragment.
#import molfocus::atoms::{view, ImpostorVertex, ShadedFragment, BOND_ORDER_BIT, view_sphere, biased_clip_depth, impostor_vertex, culled_vertex, pixel_ray, is_joint, in_depth_range, order_depth}
#ifdef OUTLINES
#import molfocus::atoms::is_halo
#endif
#import molfocus::sphere::sphere_entry
#import molfocus::shading::{shade, shade_averaged, half_vector_to, sky_visibility}
#import molfocus::optics::{coc_radius, disc_overlap_parts, disc_part_between, PI, SHARP_COC_RATIO}
#import molfocus::focal_plane::with_focal_plane
#ifdef LENS_AVERAGED_SHADING
#import molfocus::lens_average::{LensFit, lens_fit, lens_mean_towards}
#endif
#ifdef BONDS
#import molfocus::atoms::is_bond
#import molfocus::bonds::{BondRay, BondView, BondHit, view_bond, bond_vertex, bond_ray, bond_hit, bond_band_radius, sharp_bond_fragment, fragment_segment, segment_ribbon}
#import molfocus::ribbon::{is_ribbon, packed_thinness, ribbon_body_normal, ribbon_radius_at, ribbon_shading_normal}
#endif

#ifdef SHELL
// Atom indices sorted back to front by view depth, for this view.
@group(2) @binding(0) var<storage, read> draw_order: array<u32>;
#endif

#ifdef OUTLINES
// A halo's opacity, drawn before its primitive and so under it (docs/method.md "Outlines"):
// the halo holds its primitive's footprint, so of its coverage a only a - a_own shows beside
// the primitive's a_own, which under "over" takes the opacity (a - a_own) / (1 - a_own).
// Other primitives' opacities are their own.
fn halo_alpha(primitive: u32, alpha: f32, alpha_own: f32) -> f32 {
    if !is_halo(primitive & ~BOND_ORDER_BIT) {
        return alpha;
    }
    return max(alpha - alpha_own, 0.0) / max(1.0 - alpha_own, 1.0e-6);
}

// The radius of a halo's own sphere: the halo's angle less the outline's
// (src/optics/outline.rs), D sin(asin(r / D) - θ) = r cos θ - √(D² - r²) sin θ.
fn halo_own_radius(r: f32, distance: f32) -> f32 {
    let t = view.outline.angle;
    return max(r * cos(t) - sqrt(max(distance * distance - r * r, 0.0)) * sin(t), 0.0);
}
#endif

fn atom_coc(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = instance;
    let sphere = view_sphere(atom);
    let c = atom_coc(sphere);
    let sharp = c <= SHARP_COC_RATIO * sphere.w;
    // Blurred past its own radius: no part of the atom is seen by the whole lens. A cartoon's
    // joint once blurred at all: its segments' cores and bands hold the tube (the crease it
    // fills is under the blur), and its own core would show through their blur as a speck.
    // (Another layer draws it: coverage's coarse layers split the atoms by depth.)
    if c >= sphere.w || (is_joint(atom) && !sharp) || !in_depth_range(order_depth(atom, sphere)) {
        return culled_vertex(atom);
    }
    // The quad bounds the core, d <= r - c, which is all that fs_core draws.
    let core = select(sphere.w - c, sphere.w, sharp);
    return impostor_vertex(atom, vertex_index, sphere, core);
}

#ifdef SHELL
@vertex
fn vs_shell(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = draw_order[instance];
#ifdef BONDS
    if is_bond(atom) {
        return bond_shell_vertex(atom & ~BOND_ORDER_BIT, vertex_index);
    }
#endif
    let sphere = view_sphere(atom);
    let c = atom_coc(sphere);
    // In focus: all core. A cartoon's joint: its segments' shells hold the blurred tube, and
    // its own would be counted over theirs.
    if c <= SHARP_COC_RATIO * sphere.w || is_joint(atom) {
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
    return ShadedFragment(vec4<f32>(color, 1.0), biased_clip_depth(hit, in.view_position.w));
}

#ifdef SHELL
@fragment
fn fs_shell(in: ImpostorVertex) -> ShadedFragment {
#ifdef BONDS
    if in.bond_axis.w > 0.0 {
        return bond_shell(in);
    }
#endif
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = atom_coc(ray.sphere);
    let d = ray.approach.y;
    // alpha = A / (pi c^2) (an atom in focus has no shell).
    let overlap = disc_overlap_parts(d, r, c);
    var alpha = min(overlap.x / (PI * c * c), 1.0);
#ifdef OUTLINES
    let own = min(disc_overlap_parts(d, halo_own_radius(r, length(ray.sphere.xyz)), c).x / (PI * c * c), 1.0);
    alpha = halo_alpha(in.atom, alpha, own);
#endif
    // The core pass drew d <= r - c from its own quad; the two quads interpolate the ray
    // slightly differently, so the shell starts a hair inside the core's edge: an overlap
    // blends invisibly where a gap would show what is behind.
    if (c < r && d < (r - c) - 1.0e-3 * r) || alpha < 1.0 / 1024.0 {
        discard;
    }
    // Depth is tested where the lens rays that see the atom hit it at their centroid: the
    // overlap's, d S / A from the centre (X = u S of "Lit shells"). The pinhole ray's own hit,
    // or the centre plane past the radius, lies behind the core of a larger atom that this one
    // covers from in front, and the core then showed through the blur as a sharp disc.
    let centroid = d * overlap.y / max(overlap.x, 1.0e-30);
    let point = ray.dir * sphere_entry(vec2<f32>(ray.approach.x, centroid), r);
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
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), biased_clip_depth(point, in.view_position.w));
}
#endif

#ifdef BONDS
// Bonds (docs/method.md "Bonds"). The circle of confusion varies along a bond with depth: a
// fragment takes it at the axis point nearest its pinhole ray.
fn bond_coc(in: ImpostorVertex, ray: BondRay) -> f32 {
    let nearest = in.sphere.xyz + in.bond_axis.xyz * clamp(ray.approach.y, 0.0, in.bond_axis.w);
    return coc_radius(-nearest.z, view.focus_distance, view.aperture_radius);
}

// Where the whole lens sees the bond: within r - c of the axis (r its band's half-width,
// bond_band_radius), on its part outside the atoms (all of it, sharp, where the bond is in
// focus at this fragment). A ribbon's ends are its own: they fill the joints of its bends, where
// the straight segments' bands leave wedges on the outside, so its core is all of it within
// r - c of the axis.
fn in_bond_core(in: ImpostorVertex, ray: BondRay, hit: BondHit, r: f32, c: f32, margin: f32) -> bool {
    if c <= SHARP_COC_RATIO * r {
        return hit.hit;
    }
    var on_body = hit.along >= in.bond_visible.x && hit.along <= in.bond_visible.y;
#ifdef RIBBONS
    on_body = on_body || is_ribbon(in.bond_ribbon.x);
#endif
    return hit.hit && ray.approach.z < r - c - margin && on_body;
}

// The bond's largest circle of confusion: at one of its ends (c is linear in depth on each
// side of the focal plane).
fn bond_coc_bound(v: BondView) -> f32 {
    let f = view.focus_distance;
    let a = view.aperture_radius;
    return max(coc_radius(-v.a.z, f, a), coc_radius(-v.b.z, f, a));
}

// The cores' vertices are the sharp pass's (impostor.wgsl `vs_bond`): a bond's core is
// its whole cylinder, cut per fragment.
@fragment
fn fs_bond_core(in: ImpostorVertex) -> ShadedFragment {
    let ray = bond_ray(in);
    // Most of the quad lies further from the axis than any of the bond (a ribbon's too).
    if ray.approach.z > in.sphere.w {
        discard;
    }
    let hit = bond_hit(in, ray);
    if !in_bond_core(in, ray, hit, bond_band_radius(in, ray), bond_coc(in, ray), 0.0) {
        discard;
    }
    return sharp_bond_fragment(in, ray, hit);
}

#ifdef SHELL
fn bond_shell_vertex(bond: u32, vertex_index: u32) -> ImpostorVertex {
    let v = view_bond(bond);
    let c = bond_coc_bound(v);
    // A ribbon's band is never narrower than its thinner end's thickness.
    if c <= SHARP_COC_RATIO * min(v.radii.x, v.radii.y) * packed_thinness(v.ribbon) {
        return culled_vertex(bond | BOND_ORDER_BIT);
    }
    var out = bond_vertex(bond, vertex_index, v, v.radius + c);
    out.half_vector = half_vector_to(-normalize(v.a.xyz + v.b.xyz));
    return out;
}

// The bond's shell: opacity the lens coverage of its band (optics::coverage::bond_coverage),
// split between the halves by the lens's part on each side of the middle, so that a blurred
// bond blends its two colours as the reference does. A ribbon's band is as wide as its
// cross-section seen across the pinhole ray (bond_band_radius).
fn bond_shell(in: ImpostorVertex) -> ShadedFragment {
    let ray = bond_ray(in);
    let r = bond_band_radius(in, ray);
    let c = bond_coc(in, ray);
    let hit = bond_hit(in, ray);
    // As for atoms, the shell starts a hair inside the core's edge.
    if in_bond_core(in, ray, hit, r, c, 1.0e-3 * r) || c <= SHARP_COC_RATIO * r {
        discard;
    }
    let d = ray.approach.z;
    let s = ray.approach.y;
    let sin_angle = sqrt(ray.approach.w);
    let middle = clamp(0.5 * in.bond_axis.w, in.bond_visible.x, in.bond_visible.y);
    let across = disc_part_between(d - r, d + r, c);
    let part_a = disc_part_between((in.bond_visible.x - s) * sin_angle, (middle - s) * sin_angle, c);
    let part_b = disc_part_between((middle - s) * sin_angle, (in.bond_visible.y - s) * sin_angle, c);
    var alpha = min(across * (part_a + part_b), 1.0);
#ifdef OUTLINES
    // The primitive's band: narrower by the outline's angle at its distance.
    let own_r = max(r - view.outline.angle * ray.approach.x, 0.0);
    let own = min(disc_part_between(d - own_r, d + own_r, c) * (part_a + part_b), 1.0);
    alpha = halo_alpha(in.atom, alpha, own);
#endif
    if alpha < 1.0 / 1024.0 {
        discard;
    }
    let weight_b = part_b / max(part_a + part_b, 1.0e-30);
    // Depth at the ray's entry inside the radius (a ribbon's where it meets it), beyond it at
    // its closest approach.
    var entered = d < r;
#ifdef RIBBONS
    entered = entered && (hit.hit || !is_ribbon(in.bond_ribbon.x));
#endif
    let point = select(ray.dir * ray.approach.x, hit.point, entered);
#ifdef LENS_AVERAGED_SHADING
    var mean = bond_mean_normal(in, ray, c);
#ifdef RIBBONS
    if is_ribbon(in.bond_ribbon.x) {
        mean = ribbon_mean_normal(in, ray, r, c);
    }
#endif
    let shaded_a = shade_bond_half(in.albedo, mean, in.half_vector, in.occlusion);
    let shaded_b = shade_bond_half(in.albedo_b, mean, in.half_vector, in.occlusion_b);
    let color = mix(shaded_a, shaded_b, weight_b);
#else
    let color = mix(in.albedo, in.albedo_b, weight_b);
#endif
    let overlaid = with_focal_plane(color, -point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), biased_clip_depth(point, in.view_position.w));
}

#ifdef LENS_AVERAGED_SHADING
fn shade_bond_half(albedo: vec3<f32>, mean: vec3<f32>, half_vector: vec3<f32>, occlusion: vec4<f32>) -> vec3<f32> {
#ifdef FLAT_SHADING
    return albedo * sky_visibility(occlusion, mean);
#else
    return shade_averaged(albedo, mean, half_vector, view.shading, occlusion);
#endif
}

// The mean normal of the part of the cylinder the fragment's lens footprint sees. A normal
// has no part along the axis; across it, at lateral position x (from the axis, towards the
// pinhole ray's closest point at x = d), it is (x / r) across + sqrt(1 - x²/r²) towards the
// viewer, and the footprint weighs x by its chord, w(x) = sqrt(c² - (x - d)²), over the band
// |x| < r. With y = x - d: the weight's integral is W(y) = (y sqrt(c² - y²) + c² asin(y / c)) / 2,
// x w's is d W(y) - (c² - y²)^(3/2) / 3 (closed form); the part towards the viewer is summed
// by three-point Gauss-Legendre over the overlap.
fn bond_mean_normal(in: ImpostorVertex, ray: BondRay, c: f32) -> vec3<f32> {
    let r = in.sphere.w;
    let d = ray.approach.z;
    let low = max(-r, d - c);
    let high = min(r, d + c);
    let weight = chord_integral(high - d, c) - chord_integral(low - d, c);
    let moment = chord_moment(high - d, c, d) - chord_moment(low - d, c, d);
    let half = 0.5 * (high - low);
    let mid = 0.5 * (high + low);
    // Nodes 0 and ±sqrt(3/5), weights 8/9 and 5/9.
    let node = 0.7745967 * half;
    let sum = 0.8888889 * towards_weighted(mid, r, c, d)
        + 0.5555556 * (towards_weighted(mid - node, r, c, d) + towards_weighted(mid + node, r, c, d));
    let towards = sum * half / max(weight, 1.0e-30);
    let offset = ray.dir * ray.approach.x - (in.sphere.xyz + in.bond_axis.xyz * ray.approach.y);
    let across = select(vec3<f32>(0.0), offset / d, d > 1.0e-6 * r);
    let to_eye = normalize(in.bond_axis.xyz * dot(ray.dir, in.bond_axis.xyz) - ray.dir);
    return across * (moment / (max(weight, 1.0e-30) * r)) + to_eye * towards;
}

// A ribbon's mean normal over the footprint's part of its band, |x| < r (r its half-width
// across the pinhole ray, x the lateral position along the common perpendicular of the ray and
// the axis, the ray at x = d): the normals where lines along the ray at x first meet the
// ribbon's body (molfocus::ribbon `ribbon_body_normal`), weighted by the footprint's chord
// sqrt(c² - (x - d)²), summed by three-point Gauss-Legendre over the overlap.
fn ribbon_mean_normal(in: ImpostorVertex, ray: BondRay, r: f32, c: f32) -> vec3<f32> {
    let ribbon = segment_ribbon(fragment_segment(in));
    let across = normalize(cross(in.bond_axis.xyz, ray.dir));
    let offset = ray.dir * ray.approach.x - (in.sphere.xyz + in.bond_axis.xyz * ray.approach.y);
    let d = dot(offset, across);
    let radius = ribbon_radius_at(ribbon, ray.approach.y);
    let low = max(-r, d - c);
    let high = min(r, d + c);
    let half = 0.5 * (high - low);
    let mid = 0.5 * (high + low);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    // Nodes 0 and ±sqrt(3/5), weights 8/9 and 5/9.
    for (var i = 0; i < 3; i++) {
        let x = mid + half * 0.7745967 * f32(i - 1);
        let w = select(0.5555556, 0.8888889, i == 1) * sqrt(max(c * c - (x - d) * (x - d), 0.0));
        sum += ribbon_body_normal(ribbon, ray.dir, across, x, radius) * w;
        weight += w;
    }
    let mean = sum / max(weight, 1.0e-30);
    // Turned as the sharp pass shades it, keeping its length (the spread of the normals).
    return ribbon_shading_normal(mean, ray.approach.y, ribbon) * length(mean);
}

// The normal's part towards the viewer at lateral position x, times the footprint's chord.
fn towards_weighted(x: f32, r: f32, c: f32, d: f32) -> f32 {
    return sqrt(max(1.0 - x * x / (r * r), 0.0)) * sqrt(max(c * c - (x - d) * (x - d), 0.0));
}

fn chord_integral(y: f32, c: f32) -> f32 {
    let t = clamp(y, -c, c);
    return 0.5 * (t * sqrt(max(c * c - t * t, 0.0)) + c * c * asin(t / c));
}

fn chord_moment(y: f32, c: f32, d: f32) -> f32 {
    let t = clamp(y, -c, c);
    let rest = max(c * c - t * t, 0.0);
    return d * chord_integral(t, c) - rest * sqrt(rest) / 3.0;
}
#endif
#endif
#endif
