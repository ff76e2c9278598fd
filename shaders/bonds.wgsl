// Bonds as ray-cast cylinders (molfocus::cylinder) between two atoms of the atom buffers, so
// that they follow the atoms through a trajectory with nothing re-uploaded but the atoms. A
// bond is drawn in two halves, each in its atom's colour and occlusion; its flat ends lie inside
// the atoms' spheres (licorice draws the atoms at the bond radius: the spheres are its round
// caps). The cartoon's flat ribbon segments are bonds too, with a section (molfocus::ribbon):
// their ends are their own; the passes test for them only where a scene has them (RIBBONS:
// lavapipe would run the ribbons' maths for every bond). Every pass that draws bonds builds
// their vertices here, into the atoms' vertex struct (molfocus::atoms `ImpostorVertex`, its
// BONDS fields).
#define_import_path molfocus::bonds

#import molfocus::atoms::{view, primitives, ImpostorVertex, ShadedFragment, BOND_ORDER_BIT, view_sphere, view_occlusion, atom_albedo, culled_vertex, quad_vertex, clip_depth, is_halo, own_primitive, halo_radius, sphere_depth_bias, biased_clip_depth}
#import molfocus::shading::shade
#import molfocus::focal_plane::with_focal_plane
#import molfocus::sphere::quad_corner
#import molfocus::cylinder::{cylinder_quad_vertex, ray_axis_approach, cylinder_entry_offset, cylinder_entry}
#import molfocus::ribbon::{Ribbon, RIBBON_JOINS_PREVIOUS, RIBBON_JOINS_NEXT, is_ribbon, ribbon_flag, rotate_ribbon, ribbon_normal_of, unpack_ribbon, ribbon_bend, ribbon_entry, ribbon_normal, ribbon_shading_normal, ribbon_half_width, ribbon_thickened}


// A bond in view space: its atoms' centres and radii, its own radius, and its ribbon section
// with the thin axis turned into view space (0: round) and its shading's turns at its ends.
struct BondView {
    atoms: vec2<u32>,
    a: vec4<f32>,
    b: vec4<f32>,
    radius: f32,
    ribbon: u32,
    // A ribbon's half-widths at its ends (its nodes' spheres', negative where they have none:
    // `CartoonNode::gpu_sphere`); a round bond's radius twice.
    radii: vec2<f32>,
    bends: array<vec3<f32>, 2>,
}

fn view_rotation() -> mat3x3<f32> {
    let m = view.view_from_world;
    return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
}

// The record of primitive `bond` (`GpuBond`: its atoms, radius as f32 bits, ribbon); a
// halo's joins its atoms' halos.
fn bond_record(bond: u32) -> vec4<u32> {
    let record = bitcast<vec4<u32>>(primitives[own_primitive(bond)]);
    return select(record, vec4<u32>(record.xy + view.outline.first, record.zw), is_halo(bond));
}

// The bond that is primitive `bond`. A halo's radius grows as its atoms' do (seen from its
// middle: src/optics/outline.rs), and a ribbon's thickness with it.
fn view_bond(bond: u32) -> BondView {
    var record = bond_record(bond);
    var radius = bitcast<f32>(record.z);
    if is_halo(bond) {
        let middle = 0.5 * (primitives[record.x - view.outline.first].xyz + primitives[record.y - view.outline.first].xyz);
        let grown = halo_radius(radius, max(distance(middle, view.outline.eye.xyz), radius));
#ifdef RIBBONS
        record.w = ribbon_thickened(record.w, radius, grown);
#endif
        radius = grown;
    }
    var v = BondView(record.xy, view_sphere(record.x), view_sphere(record.y), radius, 0u, vec2<f32>(radius), array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0)));
#ifdef RIBBONS
    if is_ribbon(record.w) {
        v.ribbon = rotate_ribbon(record.w, view_rotation());
        v.radii = abs(vec2<f32>(v.a.w, v.b.w));
        let axis = normalize(v.b.xyz - v.a.xyz);
        let normal = ribbon_normal_of(v.ribbon, axis);
        // The ribbon segments it joins are the bonds beside it (`RibbonSection::joins`).
        if ribbon_flag(record.w, RIBBON_JOINS_PREVIOUS) {
            v.bends[0] = neighbour_bend(bond - 1u, axis, normal);
        }
        if ribbon_flag(record.w, RIBBON_JOINS_NEXT) {
            v.bends[1] = neighbour_bend(bond + 1u, axis, normal);
        }
    }
#endif
    return v;
}

// The turn from a ribbon segment's frame (axis, normal) to halfway to the neighbouring
// segment's, primitive `bond`.
fn neighbour_bend(bond: u32, axis: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let record = bond_record(bond);
    let along = view_sphere(record.y).xyz - view_sphere(record.x).xyz;
    // A segment of no length (two trace atoms at one place) has no frame to blend into.
    if dot(along, along) < 1.0e-12 {
        return vec3<f32>(0.0);
    }
    let other_axis = normalize(along);
    let other_normal = ribbon_normal_of(rotate_ribbon(record.w, view_rotation()), other_axis);
    return ribbon_bend(axis, normal, other_axis, other_normal);
}

// A bond's depth bias: a halo's is its atoms' mean (so that it sorts between them, as the draw
// order has it), 0 for the rest.
fn bond_depth_bias(v: BondView) -> f32 {
    return 0.5 * (sphere_depth_bias(v.atoms.x) + sphere_depth_bias(v.atoms.y));
}

// The view depth the draw order sorts a bond at: its middle's, with its bias.
fn bond_order_depth(v: BondView) -> f32 {
    return -0.5 * (v.a.z + v.b.z) + bond_depth_bias(v);
}

// The turns as the vertex stage hands them on (ImpostorVertex `bond_bends`) and back.
fn pack_bends(bends: array<vec3<f32>, 2>) -> vec3<u32> {
    return vec3<u32>(pack2x16snorm(bends[0].xy), pack2x16snorm(vec2<f32>(bends[0].z, bends[1].x)), pack2x16snorm(bends[1].yz));
}

fn unpack_bends(packed: vec3<u32>) -> array<vec3<f32>, 2> {
    let xy = unpack2x16snorm(packed.x);
    let zx = unpack2x16snorm(packed.y);
    let yz = unpack2x16snorm(packed.z);
    return array<vec3<f32>, 2>(vec3<f32>(xy, zx.x), vec3<f32>(zx.y, yz));
}

// A bond as the ray tests take it: its first atom's centre, unit axis, length, radius and
// ribbon section (view space).
struct Segment {
    a: vec3<f32>,
    axis: vec3<f32>,
    length: f32,
    radius: f32,
    ribbon: u32,
    radii: vec2<f32>,
    bends: array<vec3<f32>, 2>,
}

fn view_segment(v: BondView) -> Segment {
    let axis = bond_axis(v);
    return Segment(v.a.xyz, axis.xyz, axis.w, v.radius, v.ribbon, v.radii, v.bends);
}

// The segment of a bond's vertex: a ribbon's half-widths come as fractions of its radius.
fn fragment_segment(in: ImpostorVertex) -> Segment {
#ifdef RIBBONS
    let radii = unpack2x16unorm(in.bond_ribbon.y) * in.sphere.w;
    return Segment(in.sphere.xyz, in.bond_axis.xyz, in.bond_axis.w, in.sphere.w, in.bond_ribbon.x, radii, unpack_bends(in.bond_bends));
#else
    let none = array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0));
    return Segment(in.sphere.xyz, in.bond_axis.xyz, in.bond_axis.w, in.sphere.w, 0u, vec2<f32>(in.sphere.w), none);
#endif
}

fn segment_ribbon(s: Segment) -> Ribbon {
    return unpack_ribbon(s.ribbon, s.a, s.axis, s.length, s.radii, s.bends);
}

// Where the ray origin + t dir (|dir| = 1) enters the bond in front of its origin, t or -1: the
// test the sharp pass makes, for any ray (lens-mask's lens samples).
fn segment_entry(origin: vec3<f32>, dir: vec3<f32>, s: Segment) -> f32 {
#ifdef RIBBONS
    if is_ribbon(s.ribbon) {
        return ribbon_entry(origin, dir, segment_ribbon(s));
    }
#endif
    return cylinder_entry(origin, dir, s.a, s.axis, s.length, s.radius);
}

// The outward unit normal at a point of the bond's surface as it is shaded (a ribbon's turned
// into its neighbours', ribbon_shading_normal), and the point's position along the axis from
// the first atom (w).
fn segment_normal(point: vec3<f32>, s: Segment) -> vec4<f32> {
#ifdef RIBBONS
    if is_ribbon(s.ribbon) {
        let ribbon = segment_ribbon(s);
        let normal = ribbon_normal(point, ribbon);
        return vec4<f32>(ribbon_shading_normal(normal.xyz, normal.w, ribbon), normal.w);
    }
#endif
    let along = dot(point - s.a, s.axis);
    return vec4<f32>((point - s.a - s.axis * along) / s.radius, along);
}

// The bond's unit axis (from its first atom) and length.
fn bond_axis(v: BondView) -> vec4<f32> {
    let along = v.b.xyz - v.a.xyz;
    let length = length(along);
    return vec4<f32>(along / max(length, 1.0e-30), length);
}

// The vertex of a bond's quad, bounding every point within `bound` of its axis (the radius,
// larger for blur shells). Culled when an end comes within `bound` of the eye plane, or when
// the atoms' spheres hide all of it.
fn bond_vertex(bond: u32, vertex_index: u32, v: BondView, bound: f32) -> ImpostorVertex {
    let axis = bond_axis(v);
    let length = axis.w;
    // A sphere of radius R hides the cylinder of radius r to sqrt(R² - r²) from its centre.
    let r2 = v.radius * v.radius;
    let visible = vec2<f32>(sqrt(max(v.a.w * v.a.w - r2, 0.0)), length - sqrt(max(v.b.w * v.b.w - r2, 0.0)));
    let n = normalize(v.a.xyz + v.b.xyz);
    if length <= 1.0e-6 || visible.x >= visible.y || min(dot(n, v.a.xyz), dot(n, v.b.xyz)) <= bound * 1.0001 {
        return culled_vertex(bond | BOND_ORDER_BIT);
    }
    let p = cylinder_quad_vertex(v.a.xyz, v.b.xyz, bound, quad_corner(vertex_index));
    var out = quad_vertex(bond | BOND_ORDER_BIT, v.atoms.x, vec4<f32>(v.a.xyz, v.radius), p, bond_depth_bias(v));
    out.bond_axis = axis;
    out.bond_visible = visible;
    out.albedo_b = atom_albedo(v.atoms.y);
    out.occlusion_b = view_occlusion(v.atoms.y);
#ifdef RIBBONS
    out.bond_ribbon = vec2<u32>(v.ribbon, pack2x16unorm(v.radii / v.radius));
    out.bond_bends = pack_bends(v.bends);
#endif
    return out;
}

// The pixel's pinhole ray and its closest approach to the bond's axis
// (`ray_axis_approach`: t, s, distance, sin² of the angle).
struct BondRay {
    dir: vec3<f32>,
    approach: vec4<f32>,
}

fn bond_ray(in: ImpostorVertex) -> BondRay {
    let dir = normalize(in.view_position.xyz);
    return BondRay(dir, ray_axis_approach(dir, in.sphere.xyz, in.bond_axis.xyz));
}

// Where the pinhole ray enters the bond as the sharp pass draws it (`hit`): the point, the
// outward normal there and its position along the axis from the first atom, Å. A cylinder's
// ends past its atoms are not its own (the spheres cap it); a ribbon's are.
struct BondHit {
    point: vec3<f32>,
    normal: vec3<f32>,
    along: f32,
    hit: bool,
}

fn bond_hit(in: ImpostorVertex, ray: BondRay) -> BondHit {
#ifdef RIBBONS
    if is_ribbon(in.bond_ribbon.x) {
        let segment = fragment_segment(in);
        let t = ribbon_entry(vec3<f32>(0.0), ray.dir, segment_ribbon(segment));
        let point = ray.dir * t;
        let normal = segment_normal(point, segment);
        return BondHit(point, normal.xyz, normal.w, t > 0.0);
    }
#endif
    let point = ray.dir * (ray.approach.x - cylinder_entry_offset(ray.approach, in.sphere.w));
    let along = dot(point - in.sphere.xyz, in.bond_axis.xyz);
    let normal = (point - in.sphere.xyz - in.bond_axis.xyz * along) / in.sphere.w;
    return BondHit(point, normal, along, ray.approach.z <= in.sphere.w && along >= 0.0 && along <= in.bond_axis.w);
}

// The half the bond shows across from the axis where the pinhole ray passes it (the lateral
// extent of its band on the screen): a cylinder's radius, a ribbon's cross-section's support
// across the ray.
fn bond_band_radius(in: ImpostorVertex, ray: BondRay) -> f32 {
#ifdef RIBBONS
    if is_ribbon(in.bond_ribbon.x) {
        let across = cross(in.bond_axis.xyz, ray.dir);
        let ribbon = segment_ribbon(fragment_segment(in));
        let width = ribbon_half_width(ribbon, across * inverseSqrt(max(dot(across, across), 1.0e-12)), ray.approach.y);
        return max(width, 1.0e-6);
    }
#endif
    return in.sphere.w;
}

// The bond where the pinhole ray enters it (`hit`: bond_hit) as the sharp pass draws it: the
// half's atom's colour and occlusion at the surface's outward normal there, lit, at the
// entry's depth.
fn sharp_bond_fragment(in: ImpostorVertex, ray: BondRay, hit: BondHit) -> ShadedFragment {
    let second = hit.along > 0.5 * in.bond_axis.w;
    let albedo = select(in.albedo, in.albedo_b, second);
    let occlusion = select(in.occlusion, in.occlusion_b, second);
    let color = with_focal_plane(shade(albedo, hit.normal, -ray.dir, view.shading, occlusion), -hit.point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), biased_clip_depth(hit.point, in.view_position.w));
}
