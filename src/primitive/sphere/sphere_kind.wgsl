// The sphere kind (atoms, the cartoon's nodes): what every pass asks of a primitive
// (src/primitive/dispatch.rs lists the hooks; molfocus::kinds calls them), for spheres. Its
// ray cast is molfocus::sphere.
#define_import_path molfocus::sphere_kind

#import molfocus::primitives::{view, ImpostorVertex, ShadedFragment, LensQuadric, kind_entry, culled_vertex, quad_vertex, quad_corner, pixel_ray, view_sphere, sphere_depth_bias, sphere_order_depth, biased_clip_depth, clip_depth, is_joint, in_depth_range, halo_alpha, lens_disc_box, lens_quadric, sphere_sees, sphere_albedo, view_occlusion, sphere_occluded}
#import molfocus::sphere::{sphere_quad_vertex, sphere_entry, ray_entry_depth}
#import molfocus::shading::{shade, shade_averaged, half_vector_to, sky_visibility, SHADING_FLAT}
#import molfocus::optics::{coc_radius, disc_overlap_parts, PI, SHARP_COC_RATIO}
#import molfocus::focal_plane::with_focal_plane
#ifdef LENS_AVERAGED_SHADING
#import molfocus::lens_average::{LensFit, lens_fit, lens_mean_towards}
#endif

// This kind's id (`Kind::Sphere`).
const KIND: u32 = #{KIND_SPHERE_ID}u;

// Corner `vertex_index` of the quad bounding the silhouette of a sphere of radius `bound`
// around the primitive's centre (`bound` is its radius, smaller for coverage cores, larger for
// blur shells).
fn sphere_vertex(primitive: u32, vertex_index: u32, sphere: vec4<f32>, bound: f32) -> ImpostorVertex {
    let entry = kind_entry(primitive, KIND);
    let centre = sphere.xyz;
    // A sphere around the eye or reaching behind it has no silhouette quad in front of the
    // eye: a degenerate quad. So has a hidden atom (radius 0), in every pass.
    if dot(centre, centre) <= bound * bound * 1.0001 || centre.z > -bound || sphere.w <= 0.0 {
        return culled_vertex(entry);
    }
    return quad_vertex(entry, primitive, sphere, sphere_quad_vertex(centre, bound, quad_corner(vertex_index)), sphere_depth_bias(primitive));
}

fn sphere_coc(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
}

// The sharp pass: the sphere's silhouette quad, ray-cast per fragment.
fn sharp_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    let sphere = view_sphere(primitive);
    return sphere_vertex(primitive, vertex_index, sphere, sphere.w);
}

fn sharp_fragment(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    if ray.approach.y > ray.sphere.w {
        discard;
    }
    let hit = ray.dir * sphere_entry(ray.approach, ray.sphere.w);
    let normal = (hit - ray.sphere.xyz) / ray.sphere.w;
    let color = with_focal_plane(shade(in.albedo, normal, -ray.dir, view.shading, in.occlusion), -hit.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(color, 1.0), biased_clip_depth(hit, in.view_position.w));
}

// Coverage's core (docs/method.md "The shell and its opacity"): the disc d <= r - c that the
// whole lens sees, opaque; a sphere in focus is all core.
fn core_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    let sphere = view_sphere(primitive);
    let c = sphere_coc(sphere);
    let sharp = c <= SHARP_COC_RATIO * sphere.w;
    // Blurred past its own radius: no part of the sphere is seen by the whole lens. A cartoon's
    // joint once blurred at all: its segments' cores and bands hold the tube (the crease it
    // fills is under the blur), and its own core would show through their blur as a speck.
    // (Another layer draws it: coverage's coarse layers split the primitives by depth.)
    if c >= sphere.w || (is_joint(primitive) && !sharp) || !in_depth_range(sphere_order_depth(primitive, sphere)) {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    // The quad bounds the core, d <= r - c, which is all that core_fragment draws.
    let core = select(sphere.w - c, sphere.w, sharp);
    return sphere_vertex(primitive, vertex_index, sphere, core);
}

fn core_fragment(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = sphere_coc(ray.sphere);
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

// Coverage's shell: the rest, out to d = r + c, with opacity alpha(d) = A(d; r, c) / (pi c^2)
// (optics.wgsl `disc_overlap_parts`).
fn shell_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    let sphere = view_sphere(primitive);
    let c = sphere_coc(sphere);
    // In focus: all core. A cartoon's joint: its segments' shells hold the blurred tube, and
    // its own would be counted over theirs.
    if c <= SHARP_COC_RATIO * sphere.w || is_joint(primitive) {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    var out = sphere_vertex(primitive, vertex_index, sphere, sphere.w + c);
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

#ifdef OUTLINES
// The radius of a halo's own sphere: the halo's angle less the outline's
// (src/optics/outline.rs), D sin(asin(r / D) - θ) = r cos θ - √(D² - r²) sin θ.
fn halo_own_radius(r: f32, distance: f32) -> f32 {
    let t = view.outline.angle;
    return max(r * cos(t) - sqrt(max(distance * distance - r * r, 0.0)) * sin(t), 0.0);
}
#endif

fn shell_fragment(in: ImpostorVertex) -> ShadedFragment {
    let ray = pixel_ray(in);
    let r = ray.sphere.w;
    let c = sphere_coc(ray.sphere);
    let d = ray.approach.y;
    // alpha = A / (pi c^2) (a sphere in focus has no shell).
    let overlap = disc_overlap_parts(d, r, c);
    var alpha = min(overlap.x / (PI * c * c), 1.0);
#ifdef OUTLINES
    let own = min(disc_overlap_parts(d, halo_own_radius(r, length(ray.sphere.xyz)), c).x / (PI * c * c), 1.0);
    alpha = halo_alpha(in.entry, alpha, own);
#endif
    // The core pass drew d <= r - c from its own quad; the two quads interpolate the ray
    // slightly differently, so the shell starts a hair inside the core's edge: an overlap
    // blends invisibly where a gap would show what is behind.
    if (c < r && d < (r - c) - 1.0e-3 * r) || alpha < 1.0 / 1024.0 {
        discard;
    }
    // Depth is tested where the lens rays that see the sphere hit it at their centroid: the
    // overlap's, d S / A from the centre (X = u S of "Lit shells"). The pinhole ray's own hit,
    // or the centre plane past the radius, lies behind the core of a larger sphere that this
    // one covers from in front, and the core then showed through the blur as a sharp disc.
    let centroid = d * overlap.y / max(overlap.x, 1.0e-30);
    let point = ray.dir * sphere_entry(vec2<f32>(ray.approach.x, centroid), r);
    let albedo = in.albedo;
#ifdef LENS_AVERAGED_SHADING
    // The footprint's centre lies on the pixel ray at its closest approach to the centre, at
    // `offset` (length d) from it. The mean normal's part along the offset is the overlap's
    // centroid over r, d S / (A r), so it is offset S / (A r) as a vector; its part towards
    // the viewer comes from the fitted series (where the footprint holds the whole sphere,
    // d + r <= c, the mean is (0, 2/3), the series' value at its start).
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
    // Flat shading without occlusion: every point of the sphere has its colour.
    let color = albedo;
#endif
    let overlaid = with_focal_plane(color, -point.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), biased_clip_depth(point, in.view_position.w));
}

// Lens-mask's build: the quad grown by the circle of confusion, depth at the sphere's front.
fn build_vertex(primitive: u32, vertex_index: u32, jitter_per_depth: f32) -> ImpostorVertex {
    let sphere = view_sphere(primitive);
    let c = sphere_coc(sphere);
    // Jittered rays stray up to half a pixel from the pixel centre's: the quad covers them.
    let margin = jitter_per_depth * -sphere.z;
    // A sample ray strays from the pixel's pinhole ray by the circle of confusion of its depth,
    // which over the sphere's depth range z +- r reaches c + a r / z_f: every ray that can meet
    // the sphere passes within that of its centre.
    let stray = c + view.aperture_radius * sphere.w / view.focus_distance;
    var out = sphere_vertex(primitive, vertex_index, sphere, sphere.w + stray + margin);
    // Clamped to the near plane, which must not clip the blurred quads of near spheres.
    out.clip_position.z = min(clip_depth(vec3<f32>(0.0, 0.0, sphere.z + sphere.w)), 1.0) * out.clip_position.w;
    return out;
}

// Lens-mask's occluders: a sphere is its own inscribed sphere; blurred past its radius, no
// lens sample's ray is sure to enter it.
fn occluder_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    let sphere = view_sphere(primitive);
    if sphere_coc(sphere) >= sphere.w {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    return sphere_vertex(primitive, vertex_index, sphere, sphere.w);
}

// The lens points that may see the sphere from q (molfocus::primitives `lens_disc_box`).
fn lens_box(in: ImpostorVertex, q: vec3<f32>, stray: f32) -> vec4<f32> {
    return lens_disc_box(q, in.sphere, stray);
}

// The sphere's lens quadric from the pixel's focal-plane point.
struct LensTest {
    quadric: LensQuadric,
}

fn lens_test(in: ImpostorVertex, q: vec3<f32>) -> LensTest {
    return LensTest(lens_quadric(q, in.sphere));
}

// Whether the ray from `lens_point` through q_k meets the sphere: the quadric from q, or with
// jitter from q_k.
fn lens_sees(in: ImpostorVertex, test: LensTest, q_k: vec3<f32>, lens_point: vec2<f32>, jittered: bool) -> bool {
    return sphere_sees(test.quadric, in.sphere, q_k, lens_point, jittered);
}

// A fragment that found lens-mask's pool spent: shaded where the pinhole ray meets the sphere
// (or at its silhouette).
fn lost_colour(in: ImpostorVertex) -> vec3<f32> {
    let ray = pixel_ray(in);
    let r = in.sphere.w;
    let point = ray.dir * select(ray.approach.x, sphere_entry(ray.approach, r), ray.approach.y < r);
    return shade(in.albedo, normalize(point - in.sphere.xyz), -ray.dir, view.shading, in.occlusion);
}

// Lens-mask's resolve: the sphere its walk orders by (its front, z - r, the nearest a ray can
// enter it), the shape its lens samples' rays are tested against, with its depth bias.
fn ray_bound(primitive: u32) -> vec4<f32> {
    return view_sphere(primitive);
}

struct Shape {
    sphere: vec4<f32>,
    bias: f32,
}

fn ray_shape(primitive: u32, bound: vec4<f32>) -> Shape {
    return Shape(bound, sphere_depth_bias(primitive));
}

// The view depth where the ray origin + s dir (at depth z_f at s = 1) enters the sphere.
fn sample_depth(primitive: u32, shape: Shape, origin: vec3<f32>, dir: vec3<f32>) -> f32 {
    return ray_entry_depth(origin, dir, shape.sphere, view.focus_distance);
}

fn shape_bias(primitive: u32, shape: Shape) -> f32 {
    return shape.bias;
}

// What a sample's colour needs of the sphere, and whether it varies over its surface (lit, or
// occluded): the flat colour of an unoccluded sphere needs no point.
struct Look {
    albedo: vec3<f32>,
    sphere: vec4<f32>,
    occlusion: vec4<f32>,
    varies: bool,
}

fn sample_look(primitive: u32) -> Look {
    return Look(sphere_albedo(primitive), view_sphere(primitive), view_occlusion(primitive), view.shading != SHADING_FLAT || sphere_occluded(primitive));
}

// A sample's colour where its ray enters the sphere at view depth `depth`, shaded as the
// reference shades it.
fn sample_colour(primitive: u32, look: Look, origin: vec3<f32>, dir: vec3<f32>, depth: f32) -> vec3<f32> {
    if !look.varies {
        return look.albedo;
    }
    let hit = origin + dir * (depth / view.focus_distance);
    return shade(look.albedo, (hit - look.sphere.xyz) / look.sphere.w, normalize(-dir), view.shading, look.occlusion);
}
