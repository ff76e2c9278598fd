// Bonds as ray-cast cylinders (molfocus::cylinder) between two atoms of the atom buffers, so
// that they follow the atoms through a trajectory with nothing re-uploaded but the atoms. A
// bond is drawn in two halves, each in its atom's colour and occlusion; its flat ends lie inside
// the atoms' spheres (licorice draws the atoms at the bond radius: the spheres are its round
// caps). Every pass that draws bonds builds their vertices here, into the atoms' vertex
// struct (molfocus::atoms `ImpostorVertex`, its BONDS fields).
#define_import_path molfocus::bonds

#import molfocus::atoms::{view, primitives, ImpostorVertex, ShadedFragment, BOND_ORDER_BIT, view_sphere, view_occlusion, atom_albedo, culled_vertex, quad_vertex, clip_depth}
#import molfocus::shading::shade
#import molfocus::focal_plane::with_focal_plane
#import molfocus::sphere::quad_corner
#import molfocus::cylinder::{cylinder_quad_vertex, ray_axis_approach, cylinder_entry_offset}


// A bond in view space: its atoms' centres and radii, and its own radius.
struct BondView {
    atoms: vec2<u32>,
    a: vec4<f32>,
    b: vec4<f32>,
    radius: f32,
}

// The bond that is primitive `bond` (`GpuBond`: its atoms and radius, as f32 bits).
fn view_bond(bond: u32) -> BondView {
    let record = bitcast<vec4<u32>>(primitives[bond]);
    return BondView(record.xy, view_sphere(record.x), view_sphere(record.y), bitcast<f32>(record.z));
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
    var out = quad_vertex(bond | BOND_ORDER_BIT, v.atoms.x, vec4<f32>(v.a.xyz, v.radius), p);
    out.bond_axis = axis;
    out.bond_visible = visible;
    out.albedo_b = atom_albedo(v.atoms.y);
    out.occlusion_b = view_occlusion(v.atoms.y);
    return out;
}

// The pixel's pinhole ray and its closest approach to the bond's axis
// (`ray_axis_approach`: t, s, distance, sin² of the angle).
struct BondRay {
    dir: vec3<f32>,
    approach: vec4<f32>,
}

fn bond_ray(in: ImpostorVertex) -> BondRay {
    let dir = normalize(in.view_position);
    return BondRay(dir, ray_axis_approach(dir, in.sphere.xyz, in.bond_axis.xyz));
}

// Where the ray enters the bond's cylinder (approach distance within the radius): the point,
// and its position along the axis from the first atom, Å.
fn bond_entry(in: ImpostorVertex, ray: BondRay) -> vec4<f32> {
    let hit = ray.dir * (ray.approach.x - cylinder_entry_offset(ray.approach, in.sphere.w));
    return vec4<f32>(hit, dot(hit - in.sphere.xyz, in.bond_axis.xyz));
}

// The bond where the pinhole ray enters it (`entry`: bond_entry) as the sharp pass draws it:
// the half's atom's colour and occlusion at the cylinder's outward normal there, lit, at the
// entry's depth.
fn sharp_bond_fragment(in: ImpostorVertex, ray: BondRay, entry: vec4<f32>) -> ShadedFragment {
    let second = entry.w > 0.5 * in.bond_axis.w;
    let albedo = select(in.albedo, in.albedo_b, second);
    let occlusion = select(in.occlusion, in.occlusion_b, second);
    let normal = (entry.xyz - in.sphere.xyz - in.bond_axis.xyz * entry.w) / in.sphere.w;
    let color = with_focal_plane(shade(albedo, normal, -ray.dir, view.shading, occlusion), -entry.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), clip_depth(entry.xyz));
}
