// The sharp impostor pass: every atom is one instance of a 4-vertex quad that bounds its
// sphere's perspective silhouette (molfocus::atoms); the fragment shader ray-casts the
// sphere, writes the exact reverse-Z depth of the hit (clip.z / clip.w from the view's own
// projection, so spheres intersect each other and Bevy meshes correctly) and shades it.
// The accumulation reference draws this same pass once per lens sample.
#import molfocus::atoms::{view, ImpostorVertex, ShadedFragment, view_sphere, biased_clip_depth, impostor_vertex, pixel_ray}
#ifdef BONDS
#import molfocus::atoms::{culled_vertex, in_depth_range, BOND_ORDER_BIT}
#endif
#import molfocus::sphere::sphere_entry
#import molfocus::shading::shade
#import molfocus::focal_plane::with_focal_plane
#ifdef BONDS
#import molfocus::bonds::{view_bond, bond_vertex, bond_ray, bond_hit, sharp_bond_fragment, bond_order_depth}
#endif

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) atom: u32) -> ImpostorVertex {
    let sphere = view_sphere(atom);
    return impostor_vertex(atom, vertex_index, sphere, sphere.w);
}

@fragment
fn fs_main(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    if ray.approach.y > ray.sphere.w {
        discard;
    }
    let hit = ray.dir * sphere_entry(ray.approach, ray.sphere.w);
    let normal = (hit - ray.sphere.xyz) / ray.sphere.w;
    let color = with_focal_plane(shade(in.albedo, normal, -ray.dir, view.shading, in.occlusion), -hit.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), biased_clip_depth(hit, in.view_position.w));
}

#ifdef BONDS
// Bonds (molfocus::bonds): one instance per drawn bond, after the atoms, in the same pass.
@vertex
fn vs_bond(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) bond: u32) -> ImpostorVertex {
    let v = view_bond(bond);
    // Coverage's coarse layers split the bonds' cores by the depth of their middles.
    if !in_depth_range(bond_order_depth(v)) {
        return culled_vertex(bond | BOND_ORDER_BIT);
    }
    return bond_vertex(bond, vertex_index, v, v.radius);
}

@fragment
fn fs_bond(in: ImpostorVertex) -> ShadedFragment {
    let ray = bond_ray(in);
    // Most of the quad lies further from the axis than any of the bond (a ribbon's too).
    if ray.approach.z > in.sphere.w {
        discard;
    }
    // A cylinder past its ends: the atoms' spheres take over.
    let hit = bond_hit(in, ray);
    if !hit.hit {
        discard;
    }
    return sharp_bond_fragment(in, ray, hit);
}
#endif
