// Lens-mask depth of field, pass 1 of 2: one draw of the enlarged impostors builds, per pixel,
// a list of the primitives some lens sample sees there, each with its lens mask (docs/lens-mask.md;
// docs/method.md "The reference" is what the result equals). The quads are enlarged
// by the circle of confusion, as the coverage shells are. A fragment tests the ray of every
// lens sample that can meet it (its kind's `lens_box`) and sets bit k of its mask when the ray
// of sample k meets it (its kind's `lens_sees`; a sphere's `quadric_sees`): exact, not the first-order
// disc. Fragments
// with an empty mask add nothing; the others take a node of the pool (an atomic counter) and
// push it on their pixel's list (an atomic exchange of the list head). When the pool is spent
// the fragment falls back to scalar coverage: its colour, weighted by its sample count, is
// added to the pixel's `lost` sums, which the resolve composites over the exact result
// (lens_mask_resolve.wgsl).
#import molfocus::primitives::{view, ImpostorVertex, pixel_ray, clip_depth, lens_quadric, quadric_along}
#import molfocus::optics::coc_radius
#import molfocus::kinds::{build_vertex, occluder_vertex, lens_box, lens_test, lens_sees, lost_colour}
#import molfocus::lens_mask_bindings::{params, lens_pattern, cell_starts, heads, links, masks, counters, lost}
#import molfocus::lens_mask_params::{MAX_WORDS, STAT_NODES, STAT_LOST_FRAGMENTS, LOST_FIXED, band_pixel, focal_point, jitter_slot, jitter_reach}

// Entries sorted back to front by view depth (the coverage shells' order): each pixel's
// list, pushed at its head, then comes out nearly sorted front to back, which the resolve's
// insertion sort takes in linear time. Only a hint: the resolve is exact in any order.
@group(3) @binding(0) var<storage, read> draw_order: array<u32>;
// Cells per side of the lens grid (`optics::lens_pattern::LENS_GRID`).
const LENS_GRID: i32 = #{LENS_MASK_GRID};

// Every kind's quad grown by the lens (its hook); its depth is the primitive's front, for the
// depth test against the occluders of fs_occluder (see there), and forced early so that a
// hidden fragment costs nothing. Jittered rays stray up to half a pixel from the pixel
// centre's: the quad covers that, `jitter_reach` a unit of depth.
@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) instance: u32) -> ImpostorVertex {
    let jitter_per_depth = select(0.0, jitter_reach(params, view.clip_from_view, 1.0), params.jitter != 0u);
    return build_vertex(draw_order[instance], vertex_index, jitter_per_depth);
}

// Occluders (the kinds whose registration says they occlude, one draw each, their inscribed
// spheres), drawn before the lists into a depth buffer of their own: where every lens
// sample's ray enters a sphere (its fragment sees it with the whole lens, the coverage cores
// of docs/method.md), all those entries lie before the sphere's back z + r, so a primitive whose
// front lies behind that can win no sample there and is culled before it is listed. Exactly:
// the samples lie in the convex hull of the pattern's hull points, and the points of one
// nappe of the cone from q tangent to the sphere form a convex set, so when every hull point
// sees the sphere through the same nappe, every sample does.
@vertex
fn vs_occluder(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) primitive: u32) -> ImpostorVertex {
    return occluder_vertex(primitive, vertex_index);
}

// With jitter, the samples cross the focal plane anywhere in the pixel: the sphere must be seen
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

// The grid cells a box in lens units covers; (1, 1, 0, 0), none, where it misses the lens.
fn box_cells(box: vec4<f32>) -> vec4<i32> {
    let low = vec2<i32>(floor((box.xy + 1.0) * 0.5 * f32(LENS_GRID)));
    let high = vec2<i32>(floor((box.zw + 1.0) * 0.5 * f32(LENS_GRID)));
    if any(high < vec2<i32>(0)) || any(low >= vec2<i32>(LENS_GRID)) {
        return vec4<i32>(1, 1, 0, 0);
    }
    return vec4<i32>(clamp(low, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)), clamp(high, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)));
}

@fragment
#ifdef EARLY_DEPTH_TEST
@early_depth_test(force)
#endif
fn fs_build(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let ray = pixel_ray(in);
    let q = ray.dir * (view.focus_distance / -ray.dir.z);
    // The lens points that may see the primitive from q, whose samples alone are tested; with
    // jitter, the samples' focal points stray from q by up to half a pixel's diagonal, which
    // moves those points by that, scaled as q is.
    let stray = select(0.0, jitter_reach(params, view.clip_from_view, view.focus_distance), params.jitter != 0u);
    let cells = box_cells(lens_box(in, q, stray));
    let test = lens_test(in, q);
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
            if lens_sees(in, test, q_k, lens_pattern[k], params.jitter != 0u) {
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
        links[node] = vec2<u32>(atomicExchange(&heads[index], node + 1u), in.entry);
        for (var w = 0u; w < params.words; w++) {
            masks[node * params.words + w] = mask[w];
        }
        return vec4<f32>(0.0);
    }
    // The pool is spent: the primitive's colour as its kind gives it.
    atomicAdd(&counters[STAT_LOST_FRAGMENTS], 1u);
    let colour = lost_colour(in) * f32(seen);
    atomicAdd(&lost[index * 4u], u32(colour.r * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 1u], u32(colour.g * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 2u], u32(colour.b * LOST_FIXED + 0.5));
    atomicAdd(&lost[index * 4u + 3u], seen);
    return vec4<f32>(0.0);
}
