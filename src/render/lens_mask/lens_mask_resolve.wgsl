// Lens-mask depth of field, pass 2 of 2: per pixel, the fragment lists of lens_mask.wgsl
// resolved per lens sample, which is what the N-sample accumulation reference computes
// (docs/method.md "The reference"): each sample sees the nearest sphere its ray enters, or the
// background. The issue's front-to-back rule (`visible = mask & !covered`) assumes one depth
// order for all the samples of a pixel; interpenetrating atoms (every bonded pair of a
// space-filling model) break it, so the resolve keeps a depth per sample instead:
// - the pixel's nodes are taken in order of front depth z - r (the nearest any ray can enter
//   them), MAX_KEPT at a time (insertion-sorted; the lists come nearly sorted, see the draw
//   order in lens_mask.wgsl), each batch the nearest after the last;
// - each node's sphere is entered by the rays of its mask's samples, and a sample takes the
//   nearer entry; a sample whose depth is nearer than the node's front is settled, and the
//   walk stops once every sample is settled;
// - the colour is the mean over the samples, each shaded at its own entry point as the
//   reference shades it (the flat colour of an unoccluded atom needs no point).
// Every kind takes the same walk through its hooks (molfocus::kinds): the sphere it is ordered
// by, the depth where a sample's ray enters it as the build's test found it, and the colour
// there, shaded as the sharp pass shades it. Exact for lists of any length. Fragments that found the pool spent are composited over the
// result with their mean colour and summed lens coverage (scalar coverage): the one
// degradation, counted in `counters`.
// The vertex stage is Bevy's fullscreen triangle.
#import molfocus::primitives::view
#import molfocus::kinds::{Look, ray_bound, ray_shape, shape_bias, sample_depth, sample_look, sample_colour}
#import molfocus::focal_plane::with_focal_plane
#import molfocus::lens_mask_bindings::{params, lens_pattern, heads, links, masks, counters, lost}
#import molfocus::lens_mask_params::{LOST_FIXED, band_pixel, STAT_DEGRADED_PIXELS, STAT_FRAGMENTS, STAT_LONGEST_LIST, sample_ray, focal_point, jitter_slot}

const MAX_KEPT: u32 = 64u;
const MAX_SAMPLES: u32 = #{LENS_MASK_MAX_SAMPLES}u;
const NO_ATOM: u32 = 0xffffffffu;
const FAR: f32 = 3.0e38;

// Where the ray of sample k of the pixel at `position` crosses the focal plane: the pixel
// centre's point, or with jitter its own point of the pixel.
fn sample_focal_point(position: vec2<f32>, q: vec3<f32>, k: u32) -> vec3<f32> {
    if params.jitter == 0u {
        return q;
    }
    return focal_point(params, view.clip_from_view, view.focus_distance, position + lens_pattern[jitter_slot(params, k)]);
}

fn front_depth(sphere: vec4<f32>) -> f32 {
    return -sphere.z - sphere.w;
}

@fragment
fn fs_resolve(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let index = band_pixel(params, position.xy);
    let head = atomicLoad(&heads[index]);
    let lost_samples = atomicLoad(&lost[index * 4u + 3u]);
    if head == 0u && lost_samples == 0u {
        return vec4<f32>(params.background.rgb, 1.0);
    }
    let q = focal_point(params, view.clip_from_view, view.focus_distance, position.xy);
    let n = params.samples;

    // Per sample: the depth where its ray enters the nearest sphere so far, and that atom.
    var depth: array<f32, MAX_SAMPLES>;
    var owner: array<u32, MAX_SAMPLES>;
    for (var k = 0u; k < n; k++) {
        depth[k] = FAR;
        owner[k] = NO_ATOM;
    }
    var covered = 0u;
    // With every sample covered: the farthest sample depth, past which no node changes one.
    var farthest = FAR;
    var listed = 0u;
    // Nodes are ordered by (front depth, node index); a batch takes those after the cut.
    var cut_front = -FAR;
    var cut_node = 0u;
    var kept_front: array<f32, MAX_KEPT>;
    var kept_node: array<u32, MAX_KEPT>;
    var kept_sphere: array<vec4<f32>, MAX_KEPT>;
    for (var batch = 0u; ; batch++) {
        var kept = 0u;
        var next = head;
        while next != 0u {
            let node = next - 1u;
            let link = links[node];
            next = link.x;
            listed += select(0u, 1u, batch == 0u);
            let sphere = ray_bound(link.y);
            let front = front_depth(sphere);
            let after_cut = front > cut_front || (front == cut_front && node > cut_node);
            if !after_cut || front >= farthest {
                continue;
            }
            if kept == MAX_KEPT && !before(front, node, kept_front[MAX_KEPT - 1u], kept_node[MAX_KEPT - 1u]) {
                continue;
            }
            var i = min(kept, MAX_KEPT - 1u);
            while i > 0u && before(front, node, kept_front[i - 1u], kept_node[i - 1u]) {
                kept_front[i] = kept_front[i - 1u];
                kept_node[i] = kept_node[i - 1u];
                kept_sphere[i] = kept_sphere[i - 1u];
                i -= 1u;
            }
            kept_front[i] = front;
            kept_node[i] = node;
            kept_sphere[i] = sphere;
            kept = min(kept + 1u, MAX_KEPT);
        }

        var settled = false;
        for (var j = 0u; j < kept; j++) {
            let front = kept_front[j];
            if front >= farthest {
                settled = true;
                break;
            }
            let node = kept_node[j];
            let entry = links[node].y;
            // What its samples' rays test, with a halo's bias farther in every depth test
            // (docs/method.md "Outlines").
            let shape = ray_shape(entry, kept_sphere[j]);
            let bias = shape_bias(entry, shape);
            var changed = false;
            for (var w = 0u; w < params.words; w++) {
                var bits = masks[node * params.words + w];
                while bits != 0u {
                    let k = w * 32u + firstTrailingBit(bits);
                    bits &= bits - 1u;
                    if depth[k] <= front {
                        continue;
                    }
                    let ray = sample_ray(lens_pattern[k], view.aperture_radius, sample_focal_point(position.xy, q, k));
                    let t = sample_depth(entry, shape, ray.origin, ray.dir) + bias;
                    if t < depth[k] {
                        covered += select(0u, 1u, owner[k] == NO_ATOM);
                        depth[k] = t;
                        owner[k] = entry;
                        changed = true;
                    }
                }
            }
            if covered == n && changed {
                farthest = 0.0;
                for (var k = 0u; k < n; k++) {
                    farthest = max(farthest, depth[k]);
                }
            }
        }
        if settled || kept < MAX_KEPT {
            break;
        }
        cut_front = kept_front[MAX_KEPT - 1u];
        cut_node = kept_node[MAX_KEPT - 1u];
    }

    var sum = vec3<f32>(0.0);
    // What the colour needs of the last sample's primitive: runs of samples see the same one.
    var last = NO_ATOM;
    var look: Look;
    for (var k = 0u; k < n; k++) {
        let entry = owner[k];
        if entry == NO_ATOM {
            continue;
        }
        if entry != last {
            last = entry;
            look = sample_look(entry);
        }
        let ray = sample_ray(lens_pattern[k], view.aperture_radius, sample_focal_point(position.xy, q, k));
        sum += with_focal_plane(sample_colour(entry, look, ray.origin, ray.dir, depth[k]), depth[k], view.focal_plane);
    }
    var colour = (sum + params.background.rgb * f32(n - covered)) / f32(n);
    if lost_samples > 0u {
        // The pool ran out while the atoms were drawn back to front, so the lost fragments are
        // the nearest ones: their mean colour goes over the rest with their lens coverage.
        let lost_sum = vec3<f32>(
            f32(atomicLoad(&lost[index * 4u])),
            f32(atomicLoad(&lost[index * 4u + 1u])),
            f32(atomicLoad(&lost[index * 4u + 2u])),
        );
        let alpha = min(f32(lost_samples) / f32(n), 1.0);
        colour = mix(colour, lost_sum / LOST_FIXED / f32(lost_samples), alpha);
        atomicAdd(&counters[STAT_DEGRADED_PIXELS], 1u);
    }
    if listed > 0u {
        atomicAdd(&counters[STAT_FRAGMENTS], listed);
        atomicMax(&counters[STAT_LONGEST_LIST], listed);
    }
    return vec4<f32>(colour, 1.0);
}

// Whether node a comes before node b in the resolve's order.
fn before(front_a: f32, node_a: u32, front_b: f32, node_b: u32) -> bool {
    return front_a < front_b || (front_a == front_b && node_a < node_b);
}
