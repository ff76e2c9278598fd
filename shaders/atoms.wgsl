// The atom data every atom pass reads (the view, the sphere and colour buffers) and the
// instanced impostor quad they all draw.
#define_import_path molfocus::atoms

#import molfocus::sphere::{quad_corner, sphere_quad_vertex, ray_closest_approach}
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
// Per atom: centre in Å (world) in xyz, radius in Å in w.
// Then, after the atoms, per drawn bond its two atoms, its radius as f32 bits and its ribbon
// section (`GpuBond`, read by molfocus::bonds): an instance index or a draw-order entry names either.
@group(1) @binding(0) var<storage, read> primitives: array<vec4<f32>>;
// Per atom, how its surface looks (`GpuAtomLook` in src/render/gpu_types.rs): x its sRGB colour
// bytes r, g, b, a; y its ambient occlusion a + b·n (n the world normal) as four signed bytes
// a, b.x, b.y, b.z (`Occlusion::pack_snorm8` in src/occlusion/mod.rs). One buffer, not two:
// the lens-mask passes already bind as many storage buffers as lavapipe's fragment stage takes.
@group(1) @binding(1) var<storage, read> atom_looks: array<vec2<u32>>;

struct ImpostorVertex {
    @builtin(position) clip_position: vec4<f32>,
    // View-space point of the quad: the pinhole ray through this fragment; w the primitive's
    // depth bias (`sphere_depth_bias`; the same at every corner).
    @location(0) view_position: vec4<f32>,
    @location(1) @interpolate(flat) atom: u32,
    // The atom's view-space centre and radius, and its linear colour: worked out once per
    // vertex rather than per fragment (the passes are fragment-bound).
    @location(2) @interpolate(flat) sphere: vec4<f32>,
    @location(3) @interpolate(flat) albedo: vec3<f32>,
    // Lit coverage shells only (zero elsewhere): the lens-averaged normal's series for the
    // atom's footprint radius (the fields of lens_average.wgsl `LensFit`).
    @location(4) @interpolate(flat) lens_fit_p: vec4<f32>,
    @location(5) @interpolate(flat) lens_fit_pq: vec4<f32>,
    @location(6) @interpolate(flat) lens_fit_q: vec4<f32>,
    @location(7) @interpolate(flat) lens_fit_range: vec2<f32>,
    // Lit coverage shells only: the half vector of the light and the direction to the atom
    // centre's eye, which the shell's lens average takes for every lens sample's.
    @location(8) @interpolate(flat) half_vector: vec3<f32>,
    // The atom's occlusion a + b·n with b turned into view space (`view_occlusion`).
    @location(9) @interpolate(flat) occlusion: vec4<f32>,
#ifdef BONDS
    // A bond (molfocus::bonds; `sphere`, `albedo` and `occlusion` are then its first atom's
    // centre with the bond radius, colour and occlusion): the unit axis towards the second
    // atom and the length (w 0: an atom, not a bond), the part of the axis outside both atoms'
    // spheres, the second atom's colour and occlusion, and (RIBBONS) a ribbon's section with
    // its thin axis in view space (molfocus::ribbon; 0: a round bond) with its ends'
    // half-widths (as 16-bit fractions of its radius), and its shading's turns at its ends
    // (`Ribbon::bend_a`, `bend_b`, as six signed 16-bit fractions): a scene without ribbons
    // hands its fragments none of these.
    @location(10) @interpolate(flat) bond_axis: vec4<f32>,
    @location(11) @interpolate(flat) bond_visible: vec2<f32>,
    @location(12) @interpolate(flat) albedo_b: vec3<f32>,
    @location(13) @interpolate(flat) occlusion_b: vec4<f32>,
#ifdef RIBBONS
    @location(14) @interpolate(flat) bond_ribbon: vec2<u32>,
    @location(15) @interpolate(flat) bond_bends: vec3<u32>,
#endif
#endif
}

// Whether a primitive (an atom, a node or a bond, without BOND_ORDER_BIT) is a halo, and the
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

// The depth bias of an atom's primitive: a halo's (`halo_bias`), 0 for the rest.
fn sphere_depth_bias(atom: u32) -> f32 {
    if !is_halo(atom) {
        return 0.0;
    }
    let s = halo_sphere(primitives[own_primitive(atom)]);
    return halo_bias(abs(s.w), distance(s.xyz, view.outline.eye.xyz));
}

// The view depth the draw order sorts an atom at (docs/method.md "Outlines": a halo behind its
// primitive by its bias), from its view sphere.
fn order_depth(atom: u32, sphere: vec4<f32>) -> f32 {
    return -sphere.z + sphere_depth_bias(atom);
}

// A point's reverse-Z depth as a primitive of depth bias `bias` writes it: `bias` farther.
fn biased_clip_depth(p: vec3<f32>, bias: f32) -> f32 {
    return clip_depth(vec3<f32>(p.xy, p.z - bias));
}

// The atom's centre in view space (xyz) and radius (w); a halo's, grown.
fn view_sphere(atom: u32) -> vec4<f32> {
    var s = primitives[own_primitive(atom)];
    if is_halo(atom) {
        s = halo_sphere(s);
    }
    return vec4<f32>((view.view_from_world * vec4<f32>(s.xyz, 1.0)).xyz, s.w);
}

// Draw-order entries (and lens-mask nodes) with this bit are bonds, by their primitive
// (`BOND_ORDER_BIT` in src/render/gpu_types.rs); without it, atoms.
const BOND_ORDER_BIT: u32 = #{BOND_ORDER_BIT}u;

fn is_bond(primitive: u32) -> bool {
    return (primitive & BOND_ORDER_BIT) != 0u;
}

// The occlusion of an atom nothing shadows (a = 1, b = 0): `Occlusion::NONE` of
// src/occlusion/mod.rs, packed.
const UNOCCLUDED: u32 = #{UNOCCLUDED}u;

fn atom_occluded(atom: u32) -> bool {
    return !is_halo(atom) && atom_looks[atom].y != UNOCCLUDED;
}

// The atom's occlusion (a, b) for view-space normals: b turned by the view's rotation. A halo
// is unlit.
fn view_occlusion(atom: u32) -> vec4<f32> {
    if is_halo(atom) {
        return UNLIT_OCCLUSION;
    }
    let o = unpack4x8snorm(atom_looks[atom].y);
    return vec4<f32>(o.x, (view.view_from_world * vec4<f32>(o.yzw, 0.0)).xyz);
}

// A cartoon node that only fills a joint between two segments of its radius (its colour's
// alpha byte `JOINT_ALPHA` of src/render/gpu_types.rs): coverage gives it a core and no shell.
const JOINT_ALPHA: u32 = #{JOINT_ALPHA}u;

fn is_joint(atom: u32) -> bool {
    return (atom_looks[own_primitive(atom)].x >> 24u) == JOINT_ALPHA;
}

// The atom's colour; a halo's is the outline's.
fn atom_albedo(atom: u32) -> vec3<f32> {
    if is_halo(atom) {
        return unpack_srgb8(view.outline.color).rgb;
    }
    return unpack_srgb8(atom_looks[atom].x).rgb;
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

fn culled_vertex(atom: u32) -> ImpostorVertex {
    var out: ImpostorVertex;
    out.atom = atom;
    out.sphere = vec4<f32>(0.0, 0.0, -1.0, 0.0);
    out.lens_fit_p = vec4<f32>(0.0);
    out.lens_fit_pq = vec4<f32>(0.0);
    out.lens_fit_q = vec4<f32>(0.0);
    out.lens_fit_range = vec2<f32>(0.0);
    out.half_vector = vec3<f32>(0.0);
    out.occlusion = vec4<f32>(1.0, 0.0, 0.0, 0.0);
    out.clip_position = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    out.view_position = vec4<f32>(0.0, 0.0, -1.0, 0.0);
    no_bond(&out);
    return out;
}

// Clears the bond fields of an atom's vertex.
fn no_bond(out: ptr<function, ImpostorVertex>) {
#ifdef BONDS
    (*out).bond_axis = vec4<f32>(0.0);
    (*out).bond_visible = vec2<f32>(0.0);
    (*out).albedo_b = vec3<f32>(0.0);
    (*out).occlusion_b = vec4<f32>(1.0, 0.0, 0.0, 0.0);
#ifdef RIBBONS
    (*out).bond_ribbon = vec2<u32>(0u);
    (*out).bond_bends = vec3<u32>(0u);
#endif
#endif
}

// Corner `vertex_index` of the quad bounding the silhouette of a sphere of radius `bound`
// around the atom's centre (`bound` is the atom radius, smaller for coverage cores, larger for
// blur shells).
fn impostor_vertex(atom: u32, vertex_index: u32, sphere: vec4<f32>, bound: f32) -> ImpostorVertex {
    let centre = sphere.xyz;
    // A sphere around the eye or reaching behind it has no silhouette quad in front of the
    // eye: a degenerate quad. So has a hidden atom (radius 0), in every pass.
    if dot(centre, centre) <= bound * bound * 1.0001 || centre.z > -bound || sphere.w <= 0.0 {
        return culled_vertex(atom);
    }
    return quad_vertex(atom, atom, sphere, sphere_quad_vertex(centre, bound, quad_corner(vertex_index)), sphere_depth_bias(atom));
}

// The vertex at view-space quad point p of primitive `primitive` (an atom, or a bond whose
// first atom is `atom`), drawn around `sphere` (centre and radius) in `atom`'s colour and
// occlusion with the primitive's depth bias; the lit shells' and the bonds' fields cleared, for
// the passes that use them to set.
fn quad_vertex(primitive: u32, atom: u32, sphere: vec4<f32>, p: vec3<f32>, bias: f32) -> ImpostorVertex {
    var out: ImpostorVertex;
    out.atom = primitive;
    out.sphere = sphere;
    out.albedo = atom_albedo(atom);
    out.lens_fit_p = vec4<f32>(0.0);
    out.lens_fit_pq = vec4<f32>(0.0);
    out.lens_fit_q = vec4<f32>(0.0);
    out.lens_fit_range = vec2<f32>(0.0);
    out.half_vector = vec3<f32>(0.0);
    out.occlusion = view_occlusion(atom);
    no_bond(&out);
    out.view_position = vec4<f32>(p, bias);
    out.clip_position = view.clip_from_view * vec4<f32>(p, 1.0);
    return out;
}

// What the atom fragment shaders start from: the atom in view space, the pinhole ray through
// the fragment, and the ray's closest approach to the atom centre (t there, distance there).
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
