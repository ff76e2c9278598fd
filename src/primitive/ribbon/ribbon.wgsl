// The cartoon's flat ribbon segments (helices, strands, arrow heads) as ray-cast flattened
// rounded cones: the image under the squash S = I - (1 - s) (n nᵀ + x xᵀ) (n the thin axis, x
// the segment's axis, s the thickness over the width) of the round rounded cone, the hull of
// two spheres of radii R_a and R_b at the ends of the segment stretched to length L / s. So the
// body is an elliptic cone of half-axes R across (w = n x x) and s R along n, R going from R_a
// to R_b (an arrow head tapers; so do a helix's ends), and each end is a half ellipsoid of
// half-axes R across and s R along n and along x. A ray origin + t dir meets it where the
// stretched ray S⁻¹ origin + t S⁻¹ dir meets the round shape, at the same t, and the normal
// there is S⁻¹ (the inverse transpose, S being symmetric) of the round one's. In every plane
// across the width an end is the disc that fills the joint of two segments bent across their
// thin side (a helix's turn) exactly, as a sphere fills a tube's; it reaches only the ribbon's
// half-thickness past the segment, so it never shows beside the next one; and a taper's ends
// meet its neighbours' tangentially, as a tube of spheres and cones does. An arrow head's base
// is a flat face instead. Plain maths, view space or any other: the sharp pass, coverage and
// both lens-mask passes share it.
#define_import_path molfocus::ribbon

struct Ribbon {
    a: vec3<f32>,
    // Unit, towards the second end.
    axis: vec3<f32>,
    length: f32,
    // Half the width at a and at the second end, Å.
    radii: vec2<f32>,
    // The thin axis, unit and perpendicular to `axis`.
    normal: vec3<f32>,
    // Thickness over width, (0, 1].
    thinness: f32,
    // The first end is a flat face, not a half ellipsoid.
    flat_start: bool,
    // The small rotations (axis times the sine of the angle) that turn the segment's frame into
    // the frames halfway to the ribbon segments it joins at its first and second end (zero
    // where it joins none): ribbon_shading_normal turns its normals by them, as a mesh
    // interpolates its vertex normals, so that the straight segments shade as one smooth band.
    bend_a: vec3<f32>,
    bend_b: vec3<f32>,
    // Whether it joins a ribbon segment at its first and its second end.
    joins: vec2<bool>,
}

// `RibbonSection::pack` of src/representation/cartoon.rs: the thin axis as three signed bytes,
// then in the last byte the thinness (its low bits, in RIBBON_THINNESS_STEPS: 0 is a round
// bond) and the flags.
const RIBBON_THINNESS_STEPS: u32 = #{RIBBON_THINNESS_STEPS}u;
const RIBBON_JOINS_PREVIOUS: u32 = #{RIBBON_JOINS_PREVIOUS}u;
const RIBBON_JOINS_NEXT: u32 = #{RIBBON_JOINS_NEXT}u;
const RIBBON_FLAT_START: u32 = #{RIBBON_FLAT_START}u;

fn is_ribbon(packed: u32) -> bool {
    return ((packed >> 24u) & RIBBON_THINNESS_STEPS) != 0u;
}

fn ribbon_flag(packed: u32, flag: u32) -> bool {
    return ((packed >> 24u) & flag) != 0u;
}

// Thickness over width (1 for a round bond, whose packed word is 0).
fn packed_thinness(packed: u32) -> f32 {
    return select(1.0, f32((packed >> 24u) & RIBBON_THINNESS_STEPS) / f32(RIBBON_THINNESS_STEPS), is_ribbon(packed));
}

// The packed section of a ribbon of half-width `radius` grown to `grown` (an outline's halo,
// src/optics/outline.rs) as thick as it grew wide: thinness (s r + g - r) / g, rounded up to
// its steps. A round bond's word stays 0.
fn ribbon_thickened(packed: u32, radius: f32, grown: f32) -> u32 {
    if !is_ribbon(packed) {
        return packed;
    }
    let thinness = (packed_thinness(packed) * radius + grown - radius) / grown;
    let steps = clamp(u32(ceil(thinness * f32(RIBBON_THINNESS_STEPS))), 1u, RIBBON_THINNESS_STEPS);
    return (packed & ~(RIBBON_THINNESS_STEPS << 24u)) | (steps << 24u);
}

// The packed ribbon with its thin axis turned by `rotation` (world to view), for the vertex
// stage to hand the fragments.
fn rotate_ribbon(packed: u32, rotation: mat3x3<f32>) -> u32 {
    let normal = rotation * unpack4x8snorm(packed).xyz;
    return (pack4x8snorm(vec4<f32>(normal, 0.0)) & 0x00ffffffu) | (packed & 0xff000000u);
}

// The thin axis a packed word holds, perpendicular to `axis` (the bytes round it).
fn ribbon_normal_of(packed: u32, axis: vec3<f32>) -> vec3<f32> {
    let n = unpack4x8snorm(packed).xyz;
    return normalize(n - axis * dot(n, axis));
}

fn unpack_ribbon(packed: u32, a: vec3<f32>, axis: vec3<f32>, length: f32, radii: vec2<f32>, bends: array<vec3<f32>, 2>) -> Ribbon {
    let flat_start = ribbon_flag(packed, RIBBON_FLAT_START);
    let joins = vec2<bool>(ribbon_flag(packed, RIBBON_JOINS_PREVIOUS), ribbon_flag(packed, RIBBON_JOINS_NEXT));
    return Ribbon(a, axis, length, radii, ribbon_normal_of(packed, axis), packed_thinness(packed), flat_start, bends[0], bends[1], joins);
}

// Half the width at `along` (from a, Å; clamped to the segment).
fn ribbon_radius_at(r: Ribbon, along: f32) -> f32 {
    return mix(r.radii.x, r.radii.y, clamp(along / r.length, 0.0, 1.0));
}

// The rotation that turns the frame (axis, normal) of one segment into the frame halfway to
// the next's, (other_axis, other_normal): the frames' mean axis and normal. For small turns
// the rotation vector is half the sum of e x e' over an orthonormal basis e and its image e'.
fn ribbon_bend(axis: vec3<f32>, normal: vec3<f32>, other_axis: vec3<f32>, other_normal: vec3<f32>) -> vec3<f32> {
    let t = normalize(axis + other_axis);
    let m = normal + other_normal * sign(dot(normal, other_normal) + 1.0e-6);
    let n = normalize(m - t * dot(m, t));
    return 0.5 * (cross(axis, t) + cross(normal, n) + cross(cross(normal, axis), cross(n, t)));
}

// The normal a point of the segment is shaded with, from its shape's (ribbon_normal) at `along`
// (from a, Å) turned as the ribbon's smooth shading has it. Past an end that joins the next
// segment the end fills the crease of their bend, whose normals turn from one segment's to the
// other's: the body's normal there, turned halfway, stands for them.
fn ribbon_shading_normal(normal: vec3<f32>, along: f32, r: Ribbon) -> vec3<f32> {
    let crease = (along < 0.0 && r.joins.x) || (along > r.length && r.joins.y);
    let body = select(normal, normalize(normal - r.axis * dot(normal, r.axis)), crease);
    let turn = mix(r.bend_a, r.bend_b, clamp(along / r.length, 0.0, 1.0));
    return normalize(body + cross(turn, body));
}

// v stretched by 1/s along the thin axis and along the axis: the space where the ribbon is a
// round cone.
fn stretch(r: Ribbon, v: vec3<f32>) -> vec3<f32> {
    let k = 1.0 / r.thinness - 1.0;
    return v + (r.normal * dot(v, r.normal) + r.axis * dot(v, r.axis)) * k;
}

// Where the ray origin + t dir (|dir| = 1) enters the ribbon in front of its origin: t, or -1.
// In the stretched space, the nearest of the entries into the ends' spheres and the body's
// between its circles of tangency (Quilez's rounded cone); an arrow head's base keeps only the
// half of its sphere past the end and is closed by the flat face there.
fn ribbon_entry(origin: vec3<f32>, dir: vec3<f32>, r: Ribbon) -> f32 {
    // From the ray's point nearest a, for precision far from the eye; then along d (unit) at
    // parameter u.
    let t0 = dot(r.a - origin, dir);
    let o = stretch(r, origin + dir * t0 - r.a);
    let stretched = stretch(r, dir);
    let scale = length(stretched);
    let d = stretched / scale;
    let length_b = r.length / r.thinness;
    let ba = r.axis * length_b;
    let ob = o - ba;
    let ra = r.radii.x;
    let rb = r.radii.y;
    let rr = ra - rb;
    let m0 = length_b * length_b;
    let m1 = dot(ba, o);
    let m2 = dot(ba, d);
    let m3 = dot(d, o);
    let m5 = dot(o, o);
    let m6 = dot(ob, d);
    let m7 = dot(ob, ob);
    var best = 3.0e38;
    let d2 = m0 - rr * rr;
    let k2 = d2 - m2 * m2;
    let k1 = d2 * m3 - m1 * m2 + m2 * rr * ra;
    let k0 = d2 * m5 - m1 * m1 + m1 * rr * ra * 2.0 - m0 * ra * ra;
    let h = k1 * k1 - k0 * k2;
    if h >= 0.0 && k2 > 1.0e-12 * m0 {
        let u = (-sqrt(h) - k1) / k2;
        let y = m1 - ra * rr + u * m2;
        best = select(best, u, y > 0.0 && y < d2);
    }
    let h1 = m3 * m3 - m5 + ra * ra;
    if h1 >= 0.0 {
        let u = -m3 - sqrt(h1);
        best = select(best, min(best, u), !r.flat_start || dot(o + d * u, r.axis) >= 0.0);
    }
    let h2 = m6 * m6 - m7 + rb * rb;
    if h2 >= 0.0 {
        best = min(best, -m6 - sqrt(h2));
    }
    if r.flat_start {
        let e = dot(d, r.axis);
        let u = -dot(o, r.axis) / select(1.0e-6, e, abs(e) > 1.0e-6);
        let p = o + d * u;
        best = select(best, min(best, u), dot(p, p) <= ra * ra);
    }
    let world = t0 + best / scale;
    return select(-1.0, world, best < 1.0e38 && world > 0.0);
}

// The outward unit normal at a point of the ribbon's surface (its shape's, before
// ribbon_shading_normal), and its position along the axis from a (w). In the stretched space
// the rounded cone's (the regions of Quilez's distance to it): past a circle of tangency the
// sphere's, between them the cone's, which leans towards the narrower end by sin β = (R_a -
// R_b) / |ba|; stretched back.
fn ribbon_normal(point: vec3<f32>, r: Ribbon) -> vec4<f32> {
    let along = dot(point - r.a, r.axis);
    let p = stretch(r, point - r.a);
    // On the flat face the point lies at the end within rounding.
    if r.flat_start && along <= 1.0e-3 * r.radii.x * r.thinness {
        return vec4<f32>(-r.axis, along);
    }
    let length_b = r.length / r.thinness;
    let l2 = length_b * length_b;
    let rr = r.radii.x - r.radii.y;
    let a2 = l2 - rr * rr;
    let y = dot(p, r.axis) * length_b;
    let z = y - l2;
    let across = p - r.axis * dot(p, r.axis);
    let x2 = dot(across, across) * l2 * l2;
    let k = sign(rr) * rr * rr * x2;
    var gradient = across * inverseSqrt(max(dot(across, across), 1.0e-30)) * sqrt(a2) + r.axis * rr;
    if sign(z) * a2 * z * z * l2 > k {
        gradient = p - r.axis * length_b;
    } else if sign(y) * a2 * y * y * l2 < k {
        gradient = p;
    }
    return vec4<f32>(normalize(stretch(r, gradient)), along);
}

// Half the width the ribbon's body shows across unit direction `across` (perpendicular to the
// axis) at `along`: the support of its cross-section's ellipse there,
// sqrt(R² (across·w)² + s²R² (across·n)²).
fn ribbon_half_width(r: Ribbon, across: vec3<f32>, along: f32) -> f32 {
    let w = dot(across, cross(r.normal, r.axis));
    let n = dot(across, r.normal) * r.thinness;
    return ribbon_radius_at(r, along) * sqrt(w * w + n * n);
}

// The outward normal of the ribbon's body where a line of direction `dir` at signed lateral
// offset x along `across` (unit, perpendicular to the axis and to dir) first meets its
// cross-section of half-width `radius` (|x| <= ribbon_half_width; the taper's slope left out):
// in the stretched cross-section, a circle of radius R, the line's entry point over R,
// stretched back.
fn ribbon_body_normal(r: Ribbon, dir: vec3<f32>, across: vec3<f32>, x: f32, radius: f32) -> vec3<f32> {
    let w = cross(r.normal, r.axis);
    // The cross-section's 2D frame (w, n): the line's point and direction, stretched.
    let point = vec2<f32>(dot(across, w), dot(across, r.normal) / r.thinness) * x;
    let towards = normalize(vec2<f32>(dot(dir, w), dot(dir, r.normal) / r.thinness));
    let lateral = point - towards * dot(point, towards);
    let entry = lateral - towards * sqrt(max(radius * radius - dot(lateral, lateral), 0.0));
    return normalize(w * entry.x + r.normal * (entry.y / r.thinness));
}
