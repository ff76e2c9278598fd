// What the two kinds of segment between two spheres share: the cylinder (bonds, the cartoon's
// tube) and the ribbon segment (the cartoon's helices, strands and arrow heads). A segment's
// record names its two spheres in the sphere buffers, so that segments follow the atoms (and
// the cartoon's nodes) through a trajectory with nothing re-uploaded but the spheres. A
// cylinder is drawn in two halves, each in its sphere's colour and occlusion; its flat ends lie
// inside the spheres (licorice draws the atoms at the bond radius: the spheres are its round
// caps). A ribbon segment has a section (molfocus::ribbon) and ends of its own. Both kinds' hooks
// (the `segment_` functions, src/primitive/dispatch.rs) are these, each taking the kind
// (`kind`, its id; `ribbon`, whether it is the ribbon) as constants from molfocus::kinds, so
// that each compiles to its own shape's code (lavapipe runs every side of a branch), and the
// ribbon's maths is compiled in only where a pipeline draws ribbons (KIND_RIBBON).
#define_import_path molfocus::segment

#import molfocus::primitives::{view, primitives, ImpostorVertex, ShadedFragment, kind_entry, view_sphere, view_occlusion, sphere_albedo, culled_vertex, quad_vertex, quad_corner, clip_depth, is_halo, own_primitive, halo_radius, halo_alpha, sphere_depth_bias, biased_clip_depth, in_depth_range, lens_disc_box}
#import molfocus::shading::{shade, shade_averaged, half_vector_to, sky_visibility}
#import molfocus::optics::{coc_radius, disc_part_between, SHARP_COC_RATIO}
#import molfocus::focal_plane::with_focal_plane
#import molfocus::cylinder::{cylinder_quad_vertex, ray_axis_approach, cylinder_entry_offset, cylinder_entry}
#ifdef KIND_RIBBON
#import molfocus::ribbon::{Ribbon, RIBBON_JOINS_PREVIOUS, RIBBON_JOINS_NEXT, ribbon_flag, rotate_ribbon, ribbon_normal_of, unpack_ribbon, ribbon_bend, ribbon_entry, ribbon_normal, ribbon_shading_normal, ribbon_half_width, ribbon_thickened, packed_thinness, ribbon_body_normal, ribbon_radius_at}
#endif

// A segment in view space: its spheres' indices, centres and radii, its own radius, and a
// ribbon's section with the thin axis turned into view space (0: round) and its shading's
// turns at its ends.
struct SegmentView {
    atoms: vec2<u32>,
    a: vec4<f32>,
    b: vec4<f32>,
    radius: f32,
    ribbon: u32,
    // A ribbon's half-widths at its ends (its nodes' spheres', negative where they have none:
    // `CartoonNode::gpu_sphere`); a cylinder's radius twice.
    radii: vec2<f32>,
    bends: array<vec3<f32>, 2>,
}

fn view_rotation() -> mat3x3<f32> {
    let m = view.view_from_world;
    return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
}

// The record of primitive `primitive` (`GpuSegment`: its spheres, radius as f32 bits,
// section); a halo's joins its spheres' halos.
fn segment_record(primitive: u32) -> vec4<u32> {
    let record = bitcast<vec4<u32>>(primitives[own_primitive(primitive)]);
    return select(record, vec4<u32>(record.xy + view.outline.first, record.zw), is_halo(primitive));
}

// The segment that is primitive `primitive`. A halo's radius grows as its spheres' do (seen
// from its middle: src/optics/outline.rs), and a ribbon's thickness with it.
fn segment_view(primitive: u32, ribbon: bool) -> SegmentView {
    var record = segment_record(primitive);
    var radius = bitcast<f32>(record.z);
    if is_halo(primitive) {
        let middle = 0.5 * (primitives[record.x - view.outline.first].xyz + primitives[record.y - view.outline.first].xyz);
        let grown = halo_radius(radius, max(distance(middle, view.outline.eye.xyz), radius));
#ifdef KIND_RIBBON
        if ribbon {
            record.w = ribbon_thickened(record.w, radius, grown);
        }
#endif
        radius = grown;
    }
    var v = SegmentView(record.xy, view_sphere(record.x), view_sphere(record.y), radius, 0u, vec2<f32>(radius), array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0)));
#ifdef KIND_RIBBON
    if ribbon {
        v.ribbon = rotate_ribbon(record.w, view_rotation());
        v.radii = abs(vec2<f32>(v.a.w, v.b.w));
        let axis = normalize(v.b.xyz - v.a.xyz);
        let normal = ribbon_normal_of(v.ribbon, axis);
        // The ribbon segments it joins are the primitives beside it (`RibbonSection::joins`).
        if ribbon_flag(record.w, RIBBON_JOINS_PREVIOUS) {
            v.bends[0] = neighbour_bend(primitive - 1u, axis, normal);
        }
        if ribbon_flag(record.w, RIBBON_JOINS_NEXT) {
            v.bends[1] = neighbour_bend(primitive + 1u, axis, normal);
        }
    }
#endif
    return v;
}

#ifdef KIND_RIBBON
// The turn from a ribbon segment's frame (axis, normal) to halfway to the neighbouring
// segment's, primitive `primitive`.
fn neighbour_bend(primitive: u32, axis: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let record = segment_record(primitive);
    let along = view_sphere(record.y).xyz - view_sphere(record.x).xyz;
    // A segment of no length (two trace atoms at one place) has no frame to blend into.
    if dot(along, along) < 1.0e-12 {
        return vec3<f32>(0.0);
    }
    let other_axis = normalize(along);
    let other_normal = ribbon_normal_of(rotate_ribbon(record.w, view_rotation()), other_axis);
    return ribbon_bend(axis, normal, other_axis, other_normal);
}

// The turns as the vertex stage hands them on (ImpostorVertex `ribbon_bends`) and back.
fn pack_bends(bends: array<vec3<f32>, 2>) -> vec3<u32> {
    return vec3<u32>(pack2x16snorm(bends[0].xy), pack2x16snorm(vec2<f32>(bends[0].z, bends[1].x)), pack2x16snorm(bends[1].yz));
}

fn unpack_bends(packed: vec3<u32>) -> array<vec3<f32>, 2> {
    let xy = unpack2x16snorm(packed.x);
    let zx = unpack2x16snorm(packed.y);
    let yz = unpack2x16snorm(packed.z);
    return array<vec3<f32>, 2>(vec3<f32>(xy, zx.x), vec3<f32>(zx.y, yz));
}
#endif

// A segment's depth bias: a halo's is its spheres' mean (so that it sorts between them, as the
// draw order has it), 0 for the rest.
fn segment_depth_bias(v: SegmentView) -> f32 {
    return 0.5 * (sphere_depth_bias(v.atoms.x) + sphere_depth_bias(v.atoms.y));
}

// The view depth the draw order sorts a segment at: its middle's, with its bias.
fn segment_order_depth(v: SegmentView) -> f32 {
    return -0.5 * (v.a.z + v.b.z) + segment_depth_bias(v);
}

// A segment as the ray tests take it: its first sphere's centre, unit axis, length, radius and
// section (view space).
struct SegmentGeometry {
    a: vec3<f32>,
    axis: vec3<f32>,
    length: f32,
    radius: f32,
    ribbon: u32,
    radii: vec2<f32>,
    bends: array<vec3<f32>, 2>,
}

fn segment_geometry(v: SegmentView) -> SegmentGeometry {
    let axis = segment_axis(v);
    return SegmentGeometry(v.a.xyz, axis.xyz, axis.w, v.radius, v.ribbon, v.radii, v.bends);
}

// The shape of a segment's vertex: a ribbon's half-widths come as fractions of its radius.
fn fragment_geometry(in: ImpostorVertex, ribbon: bool) -> SegmentGeometry {
#ifdef KIND_RIBBON
    if ribbon {
        let radii = unpack2x16unorm(in.ribbon_section.y) * in.sphere.w;
        return SegmentGeometry(in.sphere.xyz, in.segment_axis.xyz, in.segment_axis.w, in.sphere.w, in.ribbon_section.x, radii, unpack_bends(in.ribbon_bends));
    }
#endif
    let none = array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0));
    return SegmentGeometry(in.sphere.xyz, in.segment_axis.xyz, in.segment_axis.w, in.sphere.w, 0u, vec2<f32>(in.sphere.w), none);
}

#ifdef KIND_RIBBON
fn shape_ribbon(s: SegmentGeometry) -> Ribbon {
    return unpack_ribbon(s.ribbon, s.a, s.axis, s.length, s.radii, s.bends);
}
#endif

// Where the ray origin + t dir (|dir| = 1) enters the segment in front of its origin, t or -1:
// the test the sharp pass makes, for any ray (lens-mask's lens samples).
fn segment_entry(origin: vec3<f32>, dir: vec3<f32>, s: SegmentGeometry, ribbon: bool) -> f32 {
#ifdef KIND_RIBBON
    if ribbon {
        return ribbon_entry(origin, dir, shape_ribbon(s));
    }
#endif
    return cylinder_entry(origin, dir, s.a, s.axis, s.length, s.radius);
}

// The outward unit normal at a point of the segment's surface as it is shaded (a ribbon's
// turned into its neighbours', ribbon_shading_normal), and the point's position along the axis
// from the first sphere (w).
fn segment_normal(point: vec3<f32>, s: SegmentGeometry, ribbon: bool) -> vec4<f32> {
#ifdef KIND_RIBBON
    if ribbon {
        let shape = shape_ribbon(s);
        let normal = ribbon_normal(point, shape);
        return vec4<f32>(ribbon_shading_normal(normal.xyz, normal.w, shape), normal.w);
    }
#endif
    let along = dot(point - s.a, s.axis);
    return vec4<f32>((point - s.a - s.axis * along) / s.radius, along);
}

// The segment's unit axis (from its first sphere) and length.
fn segment_axis(v: SegmentView) -> vec4<f32> {
    let along = v.b.xyz - v.a.xyz;
    let length = length(along);
    return vec4<f32>(along / max(length, 1.0e-30), length);
}

// The vertex of a segment's quad, bounding every point within `bound` of its axis (the radius,
// larger for blur shells). Culled when an end comes within `bound` of the eye plane, or when
// the spheres hide all of it.
fn segment_vertex(primitive: u32, vertex_index: u32, v: SegmentView, bound: f32, kind: u32) -> ImpostorVertex {
    let entry = kind_entry(primitive, kind);
    let axis = segment_axis(v);
    let length = axis.w;
    // A sphere of radius R hides the cylinder of radius r to sqrt(R² - r²) from its centre.
    let r2 = v.radius * v.radius;
    let visible = vec2<f32>(sqrt(max(v.a.w * v.a.w - r2, 0.0)), length - sqrt(max(v.b.w * v.b.w - r2, 0.0)));
    let n = normalize(v.a.xyz + v.b.xyz);
    if length <= 1.0e-6 || visible.x >= visible.y || min(dot(n, v.a.xyz), dot(n, v.b.xyz)) <= bound * 1.0001 {
        return culled_vertex(entry);
    }
    let p = cylinder_quad_vertex(v.a.xyz, v.b.xyz, bound, quad_corner(vertex_index));
    var out = quad_vertex(entry, v.atoms.x, vec4<f32>(v.a.xyz, v.radius), p, segment_depth_bias(v));
    out.segment_axis = axis;
    out.segment_visible = visible;
    out.albedo_b = sphere_albedo(v.atoms.y);
    out.occlusion_b = view_occlusion(v.atoms.y);
#ifdef KIND_RIBBON
    out.ribbon_section = vec2<u32>(v.ribbon, pack2x16unorm(v.radii / v.radius));
    out.ribbon_bends = pack_bends(v.bends);
#endif
    return out;
}

// The pixel's pinhole ray and its closest approach to the segment's axis
// (`ray_axis_approach`: t, s, distance, sin² of the angle).
struct SegmentRay {
    dir: vec3<f32>,
    approach: vec4<f32>,
}

fn segment_ray(in: ImpostorVertex) -> SegmentRay {
    let dir = normalize(in.view_position.xyz);
    return SegmentRay(dir, ray_axis_approach(dir, in.sphere.xyz, in.segment_axis.xyz));
}

// Where the pinhole ray enters the segment as the sharp pass draws it (`hit`): the point, the
// outward normal there and its position along the axis from the first sphere, Å. A cylinder's
// ends past its spheres are not its own (the spheres cap it); a ribbon's are.
struct SegmentHit {
    point: vec3<f32>,
    normal: vec3<f32>,
    along: f32,
    hit: bool,
}

fn segment_hit(in: ImpostorVertex, ray: SegmentRay, ribbon: bool) -> SegmentHit {
#ifdef KIND_RIBBON
    if ribbon {
        let shape = fragment_geometry(in, ribbon);
        let t = ribbon_entry(vec3<f32>(0.0), ray.dir, shape_ribbon(shape));
        let point = ray.dir * t;
        let normal = segment_normal(point, shape, ribbon);
        return SegmentHit(point, normal.xyz, normal.w, t > 0.0);
    }
#endif
    let point = ray.dir * (ray.approach.x - cylinder_entry_offset(ray.approach, in.sphere.w));
    let along = dot(point - in.sphere.xyz, in.segment_axis.xyz);
    let normal = (point - in.sphere.xyz - in.segment_axis.xyz * along) / in.sphere.w;
    return SegmentHit(point, normal, along, ray.approach.z <= in.sphere.w && along >= 0.0 && along <= in.segment_axis.w);
}

// The half the segment shows across from the axis where the pinhole ray passes it (the lateral
// extent of its band on the screen): a cylinder's radius, a ribbon's cross-section's support
// across the ray.
fn segment_band_radius(in: ImpostorVertex, ray: SegmentRay, ribbon: bool) -> f32 {
#ifdef KIND_RIBBON
    if ribbon {
        let across = cross(in.segment_axis.xyz, ray.dir);
        let shape = shape_ribbon(fragment_geometry(in, ribbon));
        let width = ribbon_half_width(shape, across * inverseSqrt(max(dot(across, across), 1.0e-12)), ray.approach.y);
        return max(width, 1.0e-6);
    }
#endif
    return in.sphere.w;
}

// The segment where the pinhole ray enters it (`hit`: segment_hit) as the sharp pass draws
// it: the half's sphere's colour and occlusion at the surface's outward normal there, lit, at
// the entry's depth.
fn sharp_segment_fragment(in: ImpostorVertex, ray: SegmentRay, hit: SegmentHit) -> ShadedFragment {
    let second = hit.along > 0.5 * in.segment_axis.w;
    let albedo = select(in.albedo, in.albedo_b, second);
    let occlusion = select(in.occlusion, in.occlusion_b, second);
    let color = with_focal_plane(shade(albedo, hit.normal, -ray.dir, view.shading, occlusion), -hit.point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), biased_clip_depth(hit.point, in.view_position.w));
}

// The sharp pass (and coverage's cores): the segment's quad, unless coverage's coarse layers
// give its core to another layer (by the depth of its middle).
fn segment_sharp_vertex(primitive: u32, vertex_index: u32, kind: u32, ribbon: bool) -> ImpostorVertex {
    let v = segment_view(primitive, ribbon);
    if !in_depth_range(segment_order_depth(v)) {
        return culled_vertex(kind_entry(primitive, kind));
    }
    return segment_vertex(primitive, vertex_index, v, v.radius, kind);
}

fn segment_sharp_fragment(in: ImpostorVertex, kind: u32, ribbon: bool) -> ShadedFragment {
    let ray = segment_ray(in);
    // Most of the quad lies further from the axis than any of the segment (a ribbon's too).
    if ray.approach.z > in.sphere.w {
        discard;
    }
    // A cylinder past its ends: the spheres take over.
    let hit = segment_hit(in, ray, ribbon);
    if !hit.hit {
        discard;
    }
    return sharp_segment_fragment(in, ray, hit);
}

// Coverage (docs/method.md "Bonds"). The circle of confusion varies along a segment with
// depth: a fragment takes it at the axis point nearest its pinhole ray.
fn segment_coc(in: ImpostorVertex, ray: SegmentRay) -> f32 {
    let nearest = in.sphere.xyz + in.segment_axis.xyz * clamp(ray.approach.y, 0.0, in.segment_axis.w);
    return coc_radius(-nearest.z, view.focus_distance, view.aperture_radius);
}

// Where the whole lens sees the segment: within r - c of the axis (r its band's half-width,
// segment_band_radius), on its part outside the spheres (all of it, sharp, where the segment is
// in focus at this fragment). A ribbon's ends are its own: they fill the joints of its bends,
// where the straight segments' bands leave wedges on the outside, so its core is all of it
// within r - c of the axis.
fn in_segment_core(in: ImpostorVertex, ray: SegmentRay, hit: SegmentHit, r: f32, c: f32, margin: f32, ribbon: bool) -> bool {
    if c <= SHARP_COC_RATIO * r {
        return hit.hit;
    }
    let on_body = (hit.along >= in.segment_visible.x && hit.along <= in.segment_visible.y) || ribbon;
    return hit.hit && ray.approach.z < r - c - margin && on_body;
}

// The segment's largest circle of confusion: at one of its ends (c is linear in depth on each
// side of the focal plane).
fn segment_coc_bound(v: SegmentView) -> f32 {
    let f = view.focus_distance;
    let a = view.aperture_radius;
    return max(coc_radius(-v.a.z, f, a), coc_radius(-v.b.z, f, a));
}

// A segment's core quad is its sharp quad: its core is its whole surface, cut per fragment.
fn segment_core_vertex(primitive: u32, vertex_index: u32, kind: u32, ribbon: bool) -> ImpostorVertex {
    return segment_sharp_vertex(primitive, vertex_index, kind, ribbon);
}

fn segment_core_fragment(in: ImpostorVertex, kind: u32, ribbon: bool) -> ShadedFragment {
    let ray = segment_ray(in);
    // Most of the quad lies further from the axis than any of the segment (a ribbon's too).
    if ray.approach.z > in.sphere.w {
        discard;
    }
    let hit = segment_hit(in, ray, ribbon);
    if !in_segment_core(in, ray, hit, segment_band_radius(in, ray, ribbon), segment_coc(in, ray), 0.0, ribbon) {
        discard;
    }
    return sharp_segment_fragment(in, ray, hit);
}

fn segment_shell_vertex(primitive: u32, vertex_index: u32, kind: u32, ribbon: bool) -> ImpostorVertex {
    let v = segment_view(primitive, ribbon);
    let c = segment_coc_bound(v);
    // A ribbon's band is never narrower than its thinner end's thickness.
    var thinnest = v.radius;
#ifdef KIND_RIBBON
    if ribbon {
        thinnest = min(v.radii.x, v.radii.y) * packed_thinness(v.ribbon);
    }
#endif
    if c <= SHARP_COC_RATIO * thinnest {
        return culled_vertex(kind_entry(primitive, kind));
    }
    var out = segment_vertex(primitive, vertex_index, v, v.radius + c, kind);
    out.half_vector = half_vector_to(-normalize(v.a.xyz + v.b.xyz));
    return out;
}

// The segment's shell: opacity the lens coverage of its band (optics::coverage::bond_coverage),
// split between the halves by the lens's part on each side of the middle, so that a blurred
// segment blends its two colours as the reference does. A ribbon's band is as wide as its
// cross-section seen across the pinhole ray (segment_band_radius).
fn segment_shell_fragment(in: ImpostorVertex, kind: u32, ribbon: bool) -> ShadedFragment {
    let ray = segment_ray(in);
    let r = segment_band_radius(in, ray, ribbon);
    let c = segment_coc(in, ray);
    let hit = segment_hit(in, ray, ribbon);
    // As for spheres, the shell starts a hair inside the core's edge.
    if in_segment_core(in, ray, hit, r, c, 1.0e-3 * r, ribbon) || c <= SHARP_COC_RATIO * r {
        discard;
    }
    let d = ray.approach.z;
    let s = ray.approach.y;
    let sin_angle = sqrt(ray.approach.w);
    let middle = clamp(0.5 * in.segment_axis.w, in.segment_visible.x, in.segment_visible.y);
    let across = disc_part_between(d - r, d + r, c);
    let part_a = disc_part_between((in.segment_visible.x - s) * sin_angle, (middle - s) * sin_angle, c);
    let part_b = disc_part_between((middle - s) * sin_angle, (in.segment_visible.y - s) * sin_angle, c);
    var alpha = min(across * (part_a + part_b), 1.0);
#ifdef OUTLINES
    // The primitive's band: narrower by the outline's angle at its distance.
    let own_r = max(r - view.outline.angle * ray.approach.x, 0.0);
    let own = min(disc_part_between(d - own_r, d + own_r, c) * (part_a + part_b), 1.0);
    alpha = halo_alpha(in.entry, alpha, own);
#endif
    if alpha < 1.0 / 1024.0 {
        discard;
    }
    let weight_b = part_b / max(part_a + part_b, 1.0e-30);
    // Depth at the ray's entry inside the radius (a ribbon's where it meets it), beyond it at
    // its closest approach.
    let entered = d < r && (hit.hit || !ribbon);
    let point = select(ray.dir * ray.approach.x, hit.point, entered);
#ifdef LENS_AVERAGED_SHADING
    var mean = cylinder_mean_normal(in, ray, c);
#ifdef KIND_RIBBON
    if ribbon {
        mean = ribbon_mean_normal(in, ray, r, c);
    }
#endif
    let shaded_a = shade_segment_half(in.albedo, mean, in.half_vector, in.occlusion);
    let shaded_b = shade_segment_half(in.albedo_b, mean, in.half_vector, in.occlusion_b);
    let color = mix(shaded_a, shaded_b, weight_b);
#else
    let color = mix(in.albedo, in.albedo_b, weight_b);
#endif
    let overlaid = with_focal_plane(color, -point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), biased_clip_depth(point, in.view_position.w));
}

#ifdef LENS_AVERAGED_SHADING
fn shade_segment_half(albedo: vec3<f32>, mean: vec3<f32>, half_vector: vec3<f32>, occlusion: vec4<f32>) -> vec3<f32> {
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
fn cylinder_mean_normal(in: ImpostorVertex, ray: SegmentRay, c: f32) -> vec3<f32> {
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
    let offset = ray.dir * ray.approach.x - (in.sphere.xyz + in.segment_axis.xyz * ray.approach.y);
    let across = select(vec3<f32>(0.0), offset / d, d > 1.0e-6 * r);
    let to_eye = normalize(in.segment_axis.xyz * dot(ray.dir, in.segment_axis.xyz) - ray.dir);
    return across * (moment / (max(weight, 1.0e-30) * r)) + to_eye * towards;
}

#ifdef KIND_RIBBON
// A ribbon's mean normal over the footprint's part of its band, |x| < r (r its half-width
// across the pinhole ray, x the lateral position along the common perpendicular of the ray and
// the axis, the ray at x = d): the normals where lines along the ray at x first meet the
// ribbon's body (molfocus::ribbon `ribbon_body_normal`), weighted by the footprint's chord
// sqrt(c² - (x - d)²), summed by three-point Gauss-Legendre over the overlap.
fn ribbon_mean_normal(in: ImpostorVertex, ray: SegmentRay, r: f32, c: f32) -> vec3<f32> {
    let ribbon = shape_ribbon(fragment_geometry(in, true));
    let across = normalize(cross(in.segment_axis.xyz, ray.dir));
    let offset = ray.dir * ray.approach.x - (in.sphere.xyz + in.segment_axis.xyz * ray.approach.y);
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
#endif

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

// Lens-mask's build: the quad grown as a sphere's is: its sample rays stray from the pinhole
// ray by the circle of confusion over the segment's depth range, at most that of its
// farther-blurred end plus a r / z_f; depth at the nearest point of the segment, for the
// occluders' test.
fn segment_build_vertex(primitive: u32, vertex_index: u32, jitter_per_depth: f32, kind: u32, ribbon: bool) -> ImpostorVertex {
    let v = segment_view(primitive, ribbon);
    let c = max(coc_radius(-v.a.z, view.focus_distance, view.aperture_radius), coc_radius(-v.b.z, view.focus_distance, view.aperture_radius));
    let far = max(-v.a.z, -v.b.z);
    let margin = jitter_per_depth * far;
    let stray = c + view.aperture_radius * v.radius / view.focus_distance;
    var out = segment_vertex(primitive, vertex_index, v, v.radius + stray + margin, kind);
    let near = max(v.a.z, v.b.z) + v.radius;
    out.clip_position.z = min(clip_depth(vec3<f32>(0.0, 0.0, near)), 1.0) * out.clip_position.w;
    return out;
}

// No lens sample is sure to enter a segment: it occludes nothing.
fn segment_occluder_vertex(primitive: u32, vertex_index: u32, kind: u32, ribbon: bool) -> ImpostorVertex {
    return culled_vertex(kind_entry(primitive, kind));
}

// Along the segment the first-order disc of `lens_disc_box` has centre (C - q z / z_f) / s
// and radius r / |s| a, s = 1 - z / z_f, with C and z linear along the axis: both are affine
// in 1 / s, so while s keeps its sign (the segment does not cross the focal plane) each edge
// of the disc's box moves monotonically, and the union of the two ends' boxes holds every
// point's. A segment across the focal plane tests every sample.
fn segment_lens_box(in: ImpostorVertex, q: vec3<f32>, stray: f32, kind: u32, ribbon: bool) -> vec4<f32> {
    let b = in.sphere.xyz + in.segment_axis.xyz * in.segment_axis.w;
    let f = view.focus_distance;
    if (1.0 + in.sphere.z / f) * (1.0 + b.z / f) <= 0.0 {
        return vec4<f32>(-2.0, -2.0, 2.0, 2.0);
    }
    let box_a = lens_disc_box(q, in.sphere, stray);
    let box_b = lens_disc_box(q, vec4<f32>(b, in.sphere.w), stray);
    return vec4<f32>(min(box_a.xy, box_b.xy), max(box_a.zw, box_b.zw));
}

// Nothing to prepare: each sample's ray is tested on its own.
struct SegmentLensTest {
    none: u32,
}

fn segment_lens_test(in: ImpostorVertex, q: vec3<f32>, kind: u32, ribbon: bool) -> SegmentLensTest {
    return SegmentLensTest(0u);
}

// Whether the ray of a lens sample (from `lens_point`, lens units) through q_k meets the
// segment: the sharp pass's test, on the sample's ray.
fn segment_lens_sees(in: ImpostorVertex, test: SegmentLensTest, q_k: vec3<f32>, lens_point: vec2<f32>, jittered: bool, kind: u32, ribbon: bool) -> bool {
    let origin = vec3<f32>(lens_point * view.aperture_radius, 0.0);
    return segment_entry(origin, normalize(q_k - origin), fragment_geometry(in, ribbon), ribbon) > 0.0;
}

// A fragment that found lens-mask's pool spent: its first half's colour, unshaded (the one
// degradation, rare).
fn segment_lost_colour(in: ImpostorVertex, kind: u32, ribbon: bool) -> vec3<f32> {
    return in.albedo;
}

// Lens-mask's resolve: the walk orders a segment by its nearest end's front (the `w` of this
// sphere is its radius, z its nearest centre's).
fn segment_ray_bound(primitive: u32, kind: u32, ribbon: bool) -> vec4<f32> {
    let v = segment_view(primitive, ribbon);
    return vec4<f32>(0.0, 0.0, max(v.a.z, v.b.z), v.radius);
}

// The segment as its lens samples' rays test it, with its depth bias.
struct SegmentShape {
    geometry: SegmentGeometry,
    bias: f32,
}

fn segment_ray_shape(primitive: u32, bound: vec4<f32>, kind: u32, ribbon: bool) -> SegmentShape {
    let v = segment_view(primitive, ribbon);
    return SegmentShape(segment_geometry(v), segment_depth_bias(v));
}

// The view depth where the ray origin + s dir (at depth z_f at s = 1) enters the segment, as the
// build tested it.
fn segment_sample_depth(primitive: u32, s: SegmentShape, origin: vec3<f32>, dir: vec3<f32>, kind: u32, ribbon: bool) -> f32 {
    let unit = normalize(dir);
    let t = segment_entry(origin, unit, s.geometry, ribbon);
    return select(3.0e38, -(origin.z + unit.z * t), t > 0.0);
}

fn segment_shape_bias(primitive: u32, s: SegmentShape, kind: u32, ribbon: bool) -> f32 {
    return s.bias;
}

// What a sample's colour needs of the segment.
struct SegmentLook {
    atoms: vec2<u32>,
    geometry: SegmentGeometry,
}

fn segment_sample_look(primitive: u32, kind: u32, ribbon: bool) -> SegmentLook {
    let v = segment_view(primitive, ribbon);
    return SegmentLook(v.atoms, segment_geometry(v));
}

// A sample's colour where its ray enters the segment at view depth `depth`: the half's sphere's
// colour and occlusion at the surface's normal there, shaded as the sharp pass shades it.
fn segment_sample_colour(primitive: u32, look: SegmentLook, origin: vec3<f32>, dir: vec3<f32>, depth: f32, kind: u32, ribbon: bool) -> vec3<f32> {
    let hit = origin + dir * (depth / view.focus_distance);
    let normal = segment_normal(hit, look.geometry, ribbon);
    let atom = select(look.atoms.x, look.atoms.y, normal.w > 0.5 * look.geometry.length);
    return shade(sphere_albedo(atom), normal.xyz, normalize(-dir), view.shading, view_occlusion(atom));
}
