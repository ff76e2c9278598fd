// What every pass over the primitives reads and every kind of primitive builds on (the kinds
// in src/primitive/, each one a folder): the view, the primitive and look buffers, the
// primitives' entries with their kind, the outlines' halos, and the vertex every kind's quad
// hands its fragments.
#define_import_path molfocus::primitives

#import molfocus::shading::{unpack_srgb8, UNLIT_OCCLUSION}

// The outlines' halos (`GpuOutline` in src/render/gpu_types.rs; src/optics/outline.rs): the
// eye they are seen from (w: the depth jump, Å), the width as an angle, the colour, and the
// first halo (primitive `first + k` is primitive k's halo; none without outlines).
struct OutlineParams {
    eye: vec4<f32>,
    angle: f32,
    color: u32,
    first: u32,
}

// Keep in sync with `GpuViewParams` in src/render/gpu_types.rs.
struct ViewParams {
    clip_from_view: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    shading: u32,
    // Lens of docs/method.md: focus distance z_f and aperture radius a, Å.
    focus_distance: f32,
    aperture_radius: f32,
    // Focal-plane overlay: the plane's view depth and its line's half-width per unit depth
    // (0: off).
    focal_plane: vec2<f32>,
    // The view depths (near, far) of the centres of the primitives whose cores are drawn
    // (coverage's coarse layers each draw a part; everything elsewhere).
    depth_range: vec2<f32>,
    outline: OutlineParams,
}

// The camera of the view (or lens sample) being drawn, a dynamic offset each.
@group(0) @binding(0) var<uniform> view: ViewParams;
// Every primitive's record, one vec4 each, kind after kind in the order of `Kind::ALL`
// (src/primitive/mod.rs): a sphere's centre (Å, world) and radius; a segment's two spheres,
// radius and section (molfocus::segment); a surface's brick (molfocus::surface), with the
// surfaces' headers after every primitive. An instance index or an entry's primitive names any.
@group(1) @binding(0) var<storage, read> primitives: array<vec4<f32>>;
// Per sphere, how its surface looks (`GpuAtomLook` in src/render/gpu_types.rs): x its sRGB colour
// bytes r, g, b, a; y its ambient occlusion a + b·n (n the world normal) as four signed bytes
// a, b.x, b.y, b.z (`Occlusion::pack_snorm8` in src/occlusion/mod.rs). One buffer, not two:
// the lens-mask passes already bind as many storage buffers as lavapipe's fragment stage takes.
@group(1) @binding(1) var<storage, read> looks: array<vec2<u32>>;
// The surfaces' grids, side by side (src/primitive/surface/ `Atlas`): each point's signed
// distance, Å, and its nearest atom's colour, which the sampler interpolates.
@group(1) @binding(2) var surface_distance: texture_3d<f32>;
@group(1) @binding(3) var surface_colour: texture_3d<f32>;
@group(1) @binding(4) var surface_sampler: sampler;

// Entries (draw-order entries, lens-mask nodes, the vertices' `entry`) are a primitive's index
// in `primitives` with its kind's id in the top bits (`Kind::entry` in src/primitive/mod.rs).
const KIND_SHIFT: u32 = #{KIND_SHIFT}u;

fn entry_kind(entry: u32) -> u32 {
    return entry >> KIND_SHIFT;
}

fn entry_primitive(entry: u32) -> u32 {
    return entry & ((1u << KIND_SHIFT) - 1u);
}

fn kind_entry(primitive: u32, kind: u32) -> u32 {
    return primitive | (kind << KIND_SHIFT);
}

// The vertex of every primitive's quad. The fields after `occlusion` are a kind's own, present
// where a pipeline draws that kind (its shader defs).
struct ImpostorVertex {
    @builtin(position) clip_position: vec4<f32>,
    // View-space point of the quad: the pinhole ray through this fragment; w the primitive's
    // depth bias (`sphere_depth_bias`; the same at every corner).
    @location(0) view_position: vec4<f32>,
    // The primitive's entry: its kind and index.
    @location(1) @interpolate(flat) entry: u32,
    // The primitive's view-space centre and radius (a segment's first sphere's centre and its
    // radius), and its linear colour: worked out once per vertex rather than per fragment (the
    // passes are fragment-bound).
    @location(2) @interpolate(flat) sphere: vec4<f32>,
    @location(3) @interpolate(flat) albedo: vec3<f32>,
    // Lit coverage shells only (zero elsewhere): the lens-averaged normal's series for the
    // sphere's footprint radius (the fields of lens_average.wgsl `LensFit`).
    @location(4) @interpolate(flat) lens_fit_p: vec4<f32>,
    @location(5) @interpolate(flat) lens_fit_pq: vec4<f32>,
    @location(6) @interpolate(flat) lens_fit_q: vec4<f32>,
    @location(7) @interpolate(flat) lens_fit_range: vec2<f32>,
    // Lit coverage shells only: the half vector of the light and the direction to the sphere
    // centre's eye, which the shell's lens average takes for every lens sample's.
    @location(8) @interpolate(flat) half_vector: vec3<f32>,
    // The primitive's occlusion a + b·n with b turned into view space (`view_occlusion`).
    @location(9) @interpolate(flat) occlusion: vec4<f32>,
#ifdef SEGMENTS
    // A segment (molfocus::segment; `sphere`, `albedo` and `occlusion` are then its first
    // sphere's centre with the segment's radius, colour and occlusion): the unit axis towards
    // the second sphere and the length, the part of the axis outside both spheres, the second
    // sphere's colour and occlusion.
    @location(10) @interpolate(flat) segment_axis: vec4<f32>,
    @location(11) @interpolate(flat) segment_visible: vec2<f32>,
    @location(12) @interpolate(flat) albedo_b: vec3<f32>,
    @location(13) @interpolate(flat) occlusion_b: vec4<f32>,
#endif
#ifdef KIND_RIBBON
    // A ribbon segment (molfocus::ribbon): its section with its thin axis in view space and
    // its ends' half-widths (as 16-bit fractions of its radius), and its shading's turns at its
    // ends (`Ribbon::bend_a`, `bend_b`, as six signed 16-bit fractions).
    @location(14) @interpolate(flat) ribbon_section: vec2<u32>,
    @location(15) @interpolate(flat) ribbon_bends: vec3<u32>,
#endif
}

// Whether a primitive (an index, without its kind) is a halo, and the
// primitive it is the halo of (itself if it is none).
fn is_halo(primitive: u32) -> bool {
    return primitive >= view.outline.first;
}

fn own_primitive(primitive: u32) -> u32 {
    return select(primitive, primitive - view.outline.first, is_halo(primitive));
}

// `halo_radius` of src/optics/outline.rs: the halo of a sphere (or round section) of radius
// r at distance d from the eye, seen under its angle plus the outline's,
// d sin(asin(r / d) + θ).
fn halo_radius(r: f32, d: f32) -> f32 {
    let sine = min(r / d, 1.0);
    return d * (sine * cos(view.outline.angle) + sqrt(1.0 - sine * sine) * sin(view.outline.angle));
}

// `halo_bias` of src/optics/outline.rs: how much farther than its surface a halo of radius
// r_h at distance d counts in every depth test, view depth, Å.
fn halo_bias(r_h: f32, d: f32) -> f32 {
    return max(view.outline.eye.w, 1.5 * sqrt(2.0 * r_h * d * view.outline.angle));
}

// `halo_sphere` of src/optics/outline.rs: the halo of a world sphere (centre, radius; a
// negative radius keeps its sign, zero stays hidden), about the same centre.
fn halo_sphere(s: vec4<f32>) -> vec4<f32> {
    let r = abs(s.w);
    let d = distance(s.xyz, view.outline.eye.xyz);
    if r == 0.0 || d <= r {
        return s;
    }
    return vec4<f32>(s.xyz, sign(s.w) * halo_radius(r, d));
}

// The depth bias of a sphere: a halo's (`halo_bias`), 0 for the rest.
fn sphere_depth_bias(primitive: u32) -> f32 {
    if !is_halo(primitive) {
        return 0.0;
    }
    let s = halo_sphere(primitives[own_primitive(primitive)]);
    return halo_bias(abs(s.w), distance(s.xyz, view.outline.eye.xyz));
}

// The view depth the draw order sorts a sphere at (docs/method.md "Outlines": a halo behind its
// primitive by its bias), from its view sphere.
fn sphere_order_depth(primitive: u32, sphere: vec4<f32>) -> f32 {
    return -sphere.z + sphere_depth_bias(primitive);
}

// A point's reverse-Z depth as a primitive of depth bias `bias` writes it: `bias` farther.
fn biased_clip_depth(p: vec3<f32>, bias: f32) -> f32 {
    return clip_depth(vec3<f32>(p.xy, p.z - bias));
}

// A halo's opacity under coverage, drawn before its primitive and so under it (docs/method.md
// "Outlines"): the halo holds its primitive's footprint, so of its coverage a only a - a_own
// shows beside the primitive's a_own, which under "over" takes the opacity
// (a - a_own) / (1 - a_own). Other primitives' opacities are their own.
fn halo_alpha(entry: u32, alpha: f32, alpha_own: f32) -> f32 {
    if !is_halo(entry_primitive(entry)) {
        return alpha;
    }
    return max(alpha - alpha_own, 0.0) / max(1.0 - alpha_own, 1.0e-6);
}

// To first order, the lens points whose ray through the focal-plane point q meets a view
// sphere (centre C at depth z) form a disc of centre (C - q z / z_f) / (1 - z / z_f) and
// radius r z_f / |z_f - z|. Its bounding box in lens units (low corner, high corner), widened
// so that the exact region (the sphere's shadow from q) always lies inside, and by `stray`, Å
// at the focal plane, that q may move; the whole lens for a sphere at the focal plane.
fn lens_disc_box(q: vec3<f32>, sphere: vec4<f32>, stray: f32) -> vec4<f32> {
    let z = -sphere.z;
    let s = 1.0 - z / view.focus_distance;
    let a = view.aperture_radius;
    if abs(s) * a <= 1.0e-3 * sphere.w {
        return vec4<f32>(-1.0, -1.0, 1.0, 1.0);
    }
    let centre = (sphere.xy - q.xy * (z / view.focus_distance)) / s / a;
    let radius = (sphere.w + stray * z / view.focus_distance) / abs(s) / a * 1.1 + 0.02;
    return vec4<f32>(centre - radius, centre + radius);
}

// A sphere's centre in view space (xyz) and radius (w); a halo's, grown.
fn view_sphere(primitive: u32) -> vec4<f32> {
    var s = primitives[own_primitive(primitive)];
    if is_halo(primitive) {
        s = halo_sphere(s);
    }
    return vec4<f32>((view.view_from_world * vec4<f32>(s.xyz, 1.0)).xyz, s.w);
}

// The occlusion of a sphere nothing shadows (a = 1, b = 0): `Occlusion::NONE` of
// src/occlusion/mod.rs, packed.
const UNOCCLUDED: u32 = #{UNOCCLUDED}u;

fn sphere_occluded(primitive: u32) -> bool {
    return !is_halo(primitive) && looks[primitive].y != UNOCCLUDED;
}

// A sphere's occlusion (a, b) for view-space normals: b turned by the view's rotation. A halo
// is unlit.
fn view_occlusion(primitive: u32) -> vec4<f32> {
    if is_halo(primitive) {
        return UNLIT_OCCLUSION;
    }
    let o = unpack4x8snorm(looks[primitive].y);
    return vec4<f32>(o.x, (view.view_from_world * vec4<f32>(o.yzw, 0.0)).xyz);
}

// A cartoon node that only fills a joint between two segments of its radius (its colour's
// alpha byte `JOINT_ALPHA` of src/render/gpu_types.rs): coverage gives it a core and no shell.
const JOINT_ALPHA: u32 = #{JOINT_ALPHA}u;

fn is_joint(primitive: u32) -> bool {
    return (looks[own_primitive(primitive)].x >> 24u) == JOINT_ALPHA;
}

// A sphere's colour; a halo's is the outline's.
fn sphere_albedo(primitive: u32) -> vec3<f32> {
    if is_halo(primitive) {
        return unpack_srgb8(view.outline.color).rgb;
    }
    return unpack_srgb8(looks[primitive].x).rgb;
}

// Whether a primitive whose centre lies at view depth `depth` has its core drawn by this view.
fn in_depth_range(depth: f32) -> bool {
    return depth >= view.depth_range.x && depth <= view.depth_range.y;
}

// Reverse-Z depth of a view-space point under the view's own projection.
fn clip_depth(p: vec3<f32>) -> f32 {
    let clip = view.clip_from_view * vec4<f32>(p, 1.0);
    return clip.z / clip.w;
}

// A vertex that draws nothing, for an entry.
fn culled_vertex(entry: u32) -> ImpostorVertex {
    var out: ImpostorVertex;
    out.entry = entry;
    out.sphere = vec4<f32>(0.0, 0.0, -1.0, 0.0);
    out.lens_fit_p = vec4<f32>(0.0);
    out.lens_fit_pq = vec4<f32>(0.0);
    out.lens_fit_q = vec4<f32>(0.0);
    out.lens_fit_range = vec2<f32>(0.0);
    out.half_vector = vec3<f32>(0.0);
    out.occlusion = vec4<f32>(1.0, 0.0, 0.0, 0.0);
    out.clip_position = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    out.view_position = vec4<f32>(0.0, 0.0, -1.0, 0.0);
    no_kind_fields(&out);
    return out;
}

// Clears the kinds' own fields of a vertex.
fn no_kind_fields(out: ptr<function, ImpostorVertex>) {
#ifdef SEGMENTS
    (*out).segment_axis = vec4<f32>(0.0);
    (*out).segment_visible = vec2<f32>(0.0);
    (*out).albedo_b = vec3<f32>(0.0);
    (*out).occlusion_b = vec4<f32>(1.0, 0.0, 0.0, 0.0);
#endif
#ifdef KIND_RIBBON
    (*out).ribbon_section = vec2<u32>(0u);
    (*out).ribbon_bends = vec3<u32>(0u);
#endif
}

// Corner (-1 or 1, -1 or 1) of the quad for vertex 0..3 of a triangle strip.
fn quad_corner(vertex_index: u32) -> vec2<f32> {
    return vec2<f32>(f32(vertex_index & 1u), f32((vertex_index >> 1u) & 1u)) * 2.0 - 1.0;
}

// The vertex at view-space quad point p of the primitive of `entry`, drawn around `sphere`
// (centre and radius) in sphere `look`'s colour and occlusion (its own, or a segment's first
// sphere's) with the primitive's depth bias; the lit shells' and the kinds' fields cleared, for
// the passes and kinds that use them to set.
fn quad_vertex(entry: u32, look: u32, sphere: vec4<f32>, p: vec3<f32>, bias: f32) -> ImpostorVertex {
    var out: ImpostorVertex;
    out.entry = entry;
    out.sphere = sphere;
    out.albedo = sphere_albedo(look);
    out.lens_fit_p = vec4<f32>(0.0);
    out.lens_fit_pq = vec4<f32>(0.0);
    out.lens_fit_q = vec4<f32>(0.0);
    out.lens_fit_range = vec2<f32>(0.0);
    out.half_vector = vec3<f32>(0.0);
    out.occlusion = view_occlusion(look);
    no_kind_fields(&out);
    out.view_position = vec4<f32>(p, bias);
    out.clip_position = view.clip_from_view * vec4<f32>(p, 1.0);
    return out;
}

// Closest approach of the ray t * dir (|dir| = 1) to a point: (t there, distance there).
// Computing the distance from the perpendicular offset rather than from b^2 - c keeps
// precision for small spheres far from the eye.
fn ray_closest_approach(dir: vec3<f32>, centre: vec3<f32>) -> vec2<f32> {
    let t = dot(dir, centre);
    return vec2<f32>(t, length(dir * t - centre));
}

// What the fragment shaders start from: the vertex's sphere in view space, the pinhole ray
// through the fragment, and the ray's closest approach to the sphere's centre (t there,
// distance there).
struct PixelRay {
    sphere: vec4<f32>,
    dir: vec3<f32>,
    approach: vec2<f32>,
}

fn pixel_ray(in: ImpostorVertex) -> PixelRay {
    let dir = normalize(in.view_position.xyz);
    return PixelRay(in.sphere, dir, ray_closest_approach(dir, in.sphere.xyz));
}

// Output of the fragment shaders that write their own depth.
struct ShadedFragment {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

// The line from lens point p (z = 0, in lens units times the aperture radius) through the
// focal-plane point q meets a view sphere when its distance from the centre is below the
// radius: with v = C - q and d = p - q, |v x d|^2 < r^2 |d|^2, that is
// (|v|^2 - r^2) |d|^2 - (v . d)^2 < 0. Exact; per pixel, a quadratic form in p.
struct LensQuadric {
    q: vec3<f32>,
    v: vec3<f32>,
    k: f32,
}

fn lens_quadric(q: vec3<f32>, sphere: vec4<f32>) -> LensQuadric {
    let v = sphere.xyz - q;
    return LensQuadric(q, v, dot(v, v) - sphere.w * sphere.w);
}

// For lens point p (lens units): v . d (its sign tells the cone's nappe) and |d|^2.
fn quadric_along(f: LensQuadric, lens_point: vec2<f32>) -> vec2<f32> {
    let d = vec3<f32>(lens_point * view.aperture_radius - f.q.xy, -f.q.z);
    return vec2<f32>(dot(f.v, d), dot(d, d));
}

fn quadric_sees(f: LensQuadric, lens_point: vec2<f32>) -> bool {
    let along = quadric_along(f, lens_point);
    return f.k * along.y < along.x * along.x;
}

// Whether the ray from `lens_point` through the focal-plane point q_k meets a view sphere: its
// quadric from the pixel's point (`quadric`), or with jitter from q_k's own.
fn sphere_sees(quadric: LensQuadric, sphere: vec4<f32>, q_k: vec3<f32>, lens_point: vec2<f32>, jittered: bool) -> bool {
    if !jittered {
        return quadric_sees(quadric, lens_point);
    }
    return quadric_sees(lens_quadric(q_k, sphere), lens_point);
}
