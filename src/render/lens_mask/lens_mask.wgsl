// Lens-mask depth of field, pass 1 of 2: one draw of the enlarged impostors builds, per pixel,
// a list of the atoms some lens sample sees there, each with its lens mask (docs/lens-mask.md;
// docs/method.md "The reference" is what the result equals). The quads are enlarged
// by the circle of confusion, as the coverage shells are. A fragment tests the ray of every
// lens sample that can meet its sphere (see `candidate_cells`) and sets bit k of its mask when
// the ray of sample k passes through the sphere (`quadric_sees`): exact, not the first-order
// disc. Fragments
// with an empty mask add nothing; the others take a node of the pool (an atomic counter) and
// push it on their pixel's list (an atomic exchange of the list head). When the pool is spent
// the fragment falls back to scalar coverage: its colour, weighted by its sample count, is
// added to the pixel's `lost` sums, which the resolve composites over the exact result
// (lens_mask_resolve.wgsl).
#import molfocus::atoms::{view, ImpostorVertex, BOND_ORDER_BIT, is_bond, view_sphere, impostor_vertex, culled_vertex, pixel_ray, clip_depth}
#import molfocus::optics::coc_radius
#import molfocus::shading::shade
#import molfocus::sphere::sphere_entry
#import molfocus::lens_mask_bindings::{params, lens_pattern, cell_starts, heads, links, masks, counters, lost}
#ifdef BONDS
#import molfocus::bonds::{view_bond, bond_vertex, fragment_segment, segment_entry}
#endif
#import molfocus::lens_mask_params::{MAX_WORDS, STAT_NODES, STAT_LOST_FRAGMENTS, LOST_FIXED, band_pixel, focal_point, jitter_slot, jitter_reach}

// Atom indices sorted back to front by view depth (the coverage shells' order): each pixel's
// list, pushed at its head, then comes out nearly sorted front to back, which the resolve's
// insertion sort takes in linear time. Only a hint: the resolve is exact in any order.
@group(3) @binding(0) var<storage, read> draw_order: array<u32>;
// Cells per side of the lens grid (`optics::lens_pattern::LENS_GRID`).
const LENS_GRID: i32 = #{LENS_MASK_GRID};

#ifdef BONDS
// A bond's quad, grown as an atom's is: its sample rays stray from the pinhole ray by the
// circle of confusion over the bond's depth range, at most that of its farther-blurred end
// plus a r / z_f; depth at the nearest point of the bond, for the occluders' test.
fn bond_build_vertex(bond: u32, vertex_index: u32) -> ImpostorVertex {
    let v = view_bond(bond);
    let c = max(coc_radius(-v.a.z, view.focus_distance, view.aperture_radius), coc_radius(-v.b.z, view.focus_distance, view.aperture_radius));
    let far = max(-v.a.z, -v.b.z);
    let margin = select(0.0, jitter_reach(params, view.clip_from_view, far), params.jitter != 0u);
    let stray = c + view.aperture_radius * v.radius / view.focus_distance;
    var out = bond_vertex(bond, vertex_index, v, v.radius + stray + margin);
    let near = max(v.a.z, v.b.z) + v.radius;
    out.clip_position.z = min(clip_depth(vec3<f32>(0.0, 0.0, near)), 1.0) * out.clip_position.w;
    return out;
}
#endif


// The quad's depth is the atom's front z - r, for the depth test against the occluders of
// fs_occluder (see there), and forced early so that a hidden fragment costs nothing.
@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let atom = draw_order[instance];
    if is_bond(atom) {
#ifdef BONDS
        return bond_build_vertex(atom & ~BOND_ORDER_BIT, vertex_index);
#else
        return culled_vertex(atom);
#endif
    }
    let sphere = view_sphere(atom);
    let c = coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
    // Jittered rays stray up to half a pixel from the pixel centre's: the quad covers them.
    let margin = select(0.0, jitter_reach(params, view.clip_from_view, -sphere.z), params.jitter != 0u);
    // A sample ray strays from the pixel's pinhole ray by the circle of confusion of its depth,
    // which over the sphere's depth range z +- r reaches c + a r / z_f: every ray that can meet
    // the sphere passes within that of its centre.
    let stray = c + view.aperture_radius * sphere.w / view.focus_distance;
    var out = impostor_vertex(atom, vertex_index, sphere, sphere.w + stray + margin);
    // Clamped to the near plane, which must not clip the blurred quads of near atoms.
    out.clip_position.z = min(clip_depth(vec3<f32>(0.0, 0.0, sphere.z + sphere.w)), 1.0) * out.clip_position.w;
    return out;
}

// Occluders, drawn before the lists into a depth buffer of their own: where every lens
// sample's ray enters an atom (its fragment sees it with the whole lens, the coverage cores
// of docs/method.md), all those entries lie before the atom's back z + r, so an atom whose
// front lies behind that can win no sample there and is culled before it is listed. Exactly:
// the samples lie in the convex hull of the pattern's hull points, and the points of one
// nappe of the cone from q tangent to the sphere form a convex set, so when every hull point
// sees the atom through the same nappe, every sample does.
@vertex
fn vs_occluder(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) atom: u32) -> ImpostorVertex {
    let sphere = view_sphere(atom);
    if coc_radius(-sphere.z, view.focus_distance, view.aperture_radius) >= sphere.w {
        return culled_vertex(atom);
    }
    return impostor_vertex(atom, vertex_index, sphere, sphere.w);
}

// With jitter, the samples cross the focal plane anywhere in the pixel: the atom must be seen
// from all four corners of it (the lens points that see it from q are, to first order, a disc
// whose centre moves linearly with q, so seen from the corners means seen from all of it).
@fragment
fn fs_occluder(in: ImpostorVertex) -> @builtin(frag_depth) f32 {
    let ray = pixel_ray(in);
    let c = coc_radius(-in.sphere.z, view.focus_distance, view.aperture_radius);
    let margin = select(0.0, jitter_reach(params, view.clip_from_view, -in.sphere.z), params.jitter != 0u);
    if ray.approach.y > in.sphere.w - c - margin {
        discard;
    }
    if params.jitter == 0u {
        occluder_hull_test(ray.dir * (view.focus_distance / -ray.dir.z), in.sphere);
    } else {
        for (var corner = 0u; corner < 4u; corner++) {
            let offset = vec2<f32>(f32(corner & 1u), f32(corner >> 1u)) - 0.5;
            occluder_hull_test(focal_point(params, view.clip_from_view, view.focus_distance, in.clip_position.xy + offset), in.sphere);
        }
    }
    return clip_depth(vec3<f32>(0.0, 0.0, in.sphere.z - in.sphere.w));
}

// Discards the fragment unless every hull point sees the sphere from q through one nappe.
fn occluder_hull_test(q: vec3<f32>, sphere: vec4<f32>) {
    let quadric = lens_quadric(q, sphere);
    // q inside the sphere (k < 0): every line through q meets it.
    var nappe = 0.0;
    for (var i = 0u; i < params.hull && quadric.k >= 0.0; i++) {
        let along = quadric_along(quadric, lens_pattern[params.samples + i]);
        if quadric.k * along.y >= along.x * along.x || along.x * nappe < 0.0 {
            discard;
        }
        nappe = along.x;
    }
}

// To first order, the lens points whose ray through q meets the atom (centre C at depth z)
// form a disc of centre (C - q z / z_f) / (1 - z / z_f) and radius r z_f / |z_f - z|. Its
// bounding box, widened so that the exact region (the sphere's shadow from q) always lies
// inside, gives the grid cells (x0, y0, x1, y1) whose samples are tested: a far-out-of-focus
// atom is seen by few samples, and only those are tested.
fn candidate_cells(q: vec3<f32>, sphere: vec4<f32>) -> vec4<i32> {
    return box_cells(candidate_box(q, sphere));
}

// The disc's box in lens units (low corner, high corner); the whole lens for an atom at the
// focal plane.
fn candidate_box(q: vec3<f32>, sphere: vec4<f32>) -> vec4<f32> {
    let z = -sphere.z;
    let s = 1.0 - z / view.focus_distance;
    let a = view.aperture_radius;
    if abs(s) * a <= 1.0e-3 * sphere.w {
        return vec4<f32>(-1.0, -1.0, 1.0, 1.0);
    }
    let centre = (sphere.xy - q.xy * (z / view.focus_distance)) / s / a;
    // Jittered samples' focal points stray from q by up to half a pixel's diagonal, which moves
    // the disc by that, scaled as q is.
    let stray = select(0.0, jitter_reach(params, view.clip_from_view, view.focus_distance), params.jitter != 0u);
    let radius = (sphere.w + stray * z / view.focus_distance) / abs(s) / a * 1.1 + 0.02;
    return vec4<f32>(centre - radius, centre + radius);
}

// The grid cells a box in lens units covers; (1, 1, 0, 0), none, where it misses the lens.
fn box_cells(box: vec4<f32>) -> vec4<i32> {
    let low = vec2<i32>(floor((box.xy + 1.0) * 0.5 * f32(LENS_GRID)));
    let high = vec2<i32>(floor((box.zw + 1.0) * 0.5 * f32(LENS_GRID)));
    if any(high < vec2<i32>(0)) || any(low >= vec2<i32>(LENS_GRID)) {
        return vec4<i32>(1, 1, 0, 0);
    }
    return vec4<i32>(clamp(low, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)), clamp(high, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)));
}

#ifdef BONDS
// A bond's candidate cells. Along the bond the first-order disc of `candidate_cells` has
// centre (C - q z / z_f) / s and radius r / |s| a, s = 1 - z / z_f, with C and z linear along
// the axis: both are affine in 1 / s, so while s keeps its sign (the bond does not cross the
// focal plane) each edge of the disc's box moves monotonically, and the union of the two ends'
// boxes holds every point's. A bond across the focal plane tests every sample.
fn bond_candidate_cells(q: vec3<f32>, in: ImpostorVertex) -> vec4<i32> {
    let b = in.sphere.xyz + in.bond_axis.xyz * in.bond_axis.w;
    let f = view.focus_distance;
    if (1.0 + in.sphere.z / f) * (1.0 + b.z / f) <= 0.0 {
        return vec4<i32>(0, 0, LENS_GRID - 1, LENS_GRID - 1);
    }
    // The union of the ends' boxes before they are clipped to the lens: the discs between
    // them sweep across whatever lies between.
    let box_a = candidate_box(q, in.sphere);
    let box_b = candidate_box(q, vec4<f32>(b, in.sphere.w));
    return box_cells(vec4<f32>(min(box_a.xy, box_b.xy), max(box_a.zw, box_b.zw)));
}
#endif

// The line from lens point p (z = 0) through q meets the sphere when its distance from the
// centre is below the radius: with v = C - q and d = p - q, |v x d|^2 < r^2 |d|^2, that is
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

// For lens point p: v . d (its sign tells the cone's nappe) and |d|^2.
fn quadric_along(f: LensQuadric, lens_point: vec2<f32>) -> vec2<f32> {
    let d = vec3<f32>(lens_point * view.aperture_radius - f.q.xy, -f.q.z);
    return vec2<f32>(dot(f.v, d), dot(d, d));
}

fn quadric_sees(f: LensQuadric, lens_point: vec2<f32>) -> bool {
    let along = quadric_along(f, lens_point);
    return f.k * along.y < along.x * along.x;
}

// Whether the ray of lens sample k, through the focal-plane point q_k, meets the fragment's
// atom (its quadric from q, or from q_k with jitter) or bond (the cylinder or ribbon test the
// sharp pass makes, on the sample's ray).
fn sample_sees(in: ImpostorVertex, quadric: LensQuadric, q_k: vec3<f32>, k: u32) -> bool {
#ifdef BONDS
    if in.bond_axis.w > 0.0 {
        let origin = vec3<f32>(lens_pattern[k] * view.aperture_radius, 0.0);
        return segment_entry(origin, normalize(q_k - origin), fragment_segment(in)) > 0.0;
    }
#endif
    if params.jitter == 0u {
        return quadric_sees(quadric, lens_pattern[k]);
    }
    return quadric_sees(lens_quadric(q_k, in.sphere), lens_pattern[k]);
}

@fragment
#ifdef EARLY_DEPTH_TEST
@early_depth_test(force)
#endif
fn fs_build(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let ray = pixel_ray(in);
    let q = ray.dir * (view.focus_distance / -ray.dir.z);
    var cells = candidate_cells(q, in.sphere);
#ifdef BONDS
    if in.bond_axis.w > 0.0 {
        cells = bond_candidate_cells(q, in);
    }
#endif
    let quadric = lens_quadric(q, in.sphere);
    // The samples come in increasing k (rows of cells in order), so a mask word is built in a
    // register and stored once.
    var mask: array<u32, MAX_WORDS>;
    var word = 0u;
    var bits = 0u;
    var seen = 0u;
    for (var cy = cells.y; cy <= cells.w; cy++) {
        // A row's cells are contiguous in the sorted pattern.
        let first = cell_starts[u32(cy * LENS_GRID + cells.x)];
        let last = cell_starts[u32(cy * LENS_GRID + cells.z + 1)];
        for (var k = first; k < last; k++) {
            var q_k = q;
            if params.jitter != 0u {
                q_k = focal_point(params, view.clip_from_view, view.focus_distance, in.clip_position.xy + lens_pattern[jitter_slot(params, k)]);
            }
            if sample_sees(in, quadric, q_k, k) {
                if k >> 5u != word {
                    mask[word] = bits;
                    word = k >> 5u;
                    bits = 0u;
                }
                bits |= 1u << (k & 31u);
                seen += 1u;
            }
        }
    }
    mask[word] = bits;
    if seen == 0u {
        return vec4<f32>(0.0);
    }
    let index = band_pixel(params, in.clip_position.xy);
    let node = atomicAdd(&counters[STAT_NODES], 1u);
    if node < params.capacity {
        links[node] = vec2<u32>(atomicExchange(&heads[index], node + 1u), in.atom);
        for (var w = 0u; w < params.words; w++) {
            masks[node * params.words + w] = mask[w];
        }
        return vec4<f32>(0.0);
    }
    // The pool is spent: the atom shaded where the pinhole ray meets it (or at its silhouette).
    atomicAdd(&counters[STAT_LOST_FRAGMENTS], 1u);
    let r = in.sphere.w;
    let point = ray.dir * select(ray.approach.x, sphere_entry(ray.approach, r), ray.approach.y < r);
    var colour = shade(in.albedo, normalize(point - in.sphere.xyz), -ray.dir, view.shading, in.occlusion) * f32(seen);
#ifdef BONDS
    // A bond: its first half's colour, unshaded (the one degradation, rare).
    colour = select(colour, in.albedo * f32(seen), in.bond_axis.w > 0.0);
#endif
    atomicAdd(&lost[index * 4u], u32(colour.r * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 1u], u32(colour.g * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 2u], u32(colour.b * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 3u], seen);
    return vec4<f32>(0.0);
}
