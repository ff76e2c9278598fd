// Exact lens-sample depth of field in a few passes of the enlarged impostors ("lens mask";
// dof-method.md "The reference" is what it equals). For the pixel whose pinhole ray meets the
// focal plane (depth z_f) at q, lens sample k at lens point p_k (view space, z = 0) sees along
// the ray from p_k through q: exactly the ray the accumulation reference casts for that pixel
// with its sheared sample camera. Each atom fragment (quads enlarged by the CoC, as the
// coverage shells) ray-casts its sphere for every lens sample of the current chunk:
// - fs_nearest keeps, per pixel and sample, the nearest hit depth (atomicMax of the inverted
//   float bits: positive floats order as their bits);
// - fs_accumulate adds the shaded colour of the hits that are that nearest one, and counts them;
// - lens_mask_composite.wgsl divides by N, the samples no atom took showing the background.
// Order-independent, so no sorting and no per-pixel lists: memory is one word per pixel and
// sample of a chunk, and chunks bound it.
#import molfocus::atoms::{view, ImpostorVertex, view_sphere, impostor_vertex, pixel_ray}
#import molfocus::optics::coc_radius
#import molfocus::shading::shade
#import molfocus::lens_mask_params::{MaskParams, FIXED}


@group(2) @binding(0) var<uniform> params: MaskParams;
// The lens pattern: N points of the unit disc (scaled by the aperture radius), the
// reference's own.
@group(2) @binding(1) var<storage, read> lens_pattern: array<vec2<f32>>;
// Per pixel and chunk sample: inverted bits of the nearest hit depth (0: none yet).
@group(2) @binding(2) var<storage, read_write> nearest: array<atomic<u32>>;
// Per pixel: colour sums in 1/65536 and the number of samples that hit an atom.
@group(2) @binding(3) var<storage, read_write> sums: array<atomic<u32>>;
// The lens pattern is sorted into a LENS_GRID x LENS_GRID grid over [-1, 1]^2: the samples of
// cell i are lens_pattern[cell_starts[i]..cell_starts[i + 1]].
@group(2) @binding(4) var<storage, read> cell_starts: array<u32>;
const LENS_GRID: i32 = 16;


@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, @builtin(instance_index) atom: u32) -> ImpostorVertex {
    let sphere = view_sphere(atom);
    let c = coc_radius(-sphere.z, view.focus_distance, view.aperture_radius);
    return impostor_vertex(atom, vertex_index, sphere, sphere.w + c);
}

// Where the ray of lens sample `k` (from p_k through q) enters the sphere: the hit point, or
// w < 0 when it misses.
fn sample_hit(k: u32, q: vec3<f32>, sphere: vec4<f32>) -> vec4<f32> {
    let origin = vec3<f32>(lens_pattern[k] * view.aperture_radius, 0.0);
    let dir = normalize(q - origin);
    let oc = sphere.xyz - origin;
    let t = dot(oc, dir);
    let h2 = dot(oc, oc) - t * t;
    let r2 = sphere.w * sphere.w;
    if h2 > r2 {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    let t_hit = t - sqrt(r2 - h2);
    return vec4<f32>(origin + dir * t_hit, select(-1.0, 1.0, t_hit > 0.0));
}

struct PixelSamples {
    q: vec3<f32>,
    first: u32,
    // The grid cells (x0, y0, x1, y1) that can hold lens points seeing the atom.
    cells: vec4<i32>,
}

// To first order, the lens points whose ray through q meets the atom (centre C at depth z)
// form a disc of centre (C - q z / z_f) / (1 - z / z_f) and radius r z_f / |z_f - z| (lens-mask
// issue, "The idea"). Its bounding box, widened so that the exact region (the sphere's shadow
// from q) always lies inside, picks the grid cells to test: a far-out-of-focus atom is seen by
// few samples, and only those are ray-cast.
fn pixel_samples(in: ImpostorVertex) -> PixelSamples {
    let ray = pixel_ray(in);
    let q = ray.dir * (view.focus_distance / -ray.dir.z);
    let pixel = vec2<u32>(floor(in.clip_position.xy));
    let z = -in.sphere.z;
    let s = 1.0 - z / view.focus_distance;
    var cells = vec4<i32>(0, 0, LENS_GRID - 1, LENS_GRID - 1);
    let a = view.aperture_radius;
    if abs(s) * a > 1.0e-3 * in.sphere.w {
        let centre = (in.sphere.xy - q.xy * (z / view.focus_distance)) / s / a;
        let radius = in.sphere.w / abs(s) / a * 1.1 + 0.02;
        let low = vec2<i32>(floor((centre - radius + 1.0) * 0.5 * f32(LENS_GRID)));
        let high = vec2<i32>(floor((centre + radius + 1.0) * 0.5 * f32(LENS_GRID)));
        cells = vec4<i32>(clamp(low, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)), clamp(high, vec2<i32>(0), vec2<i32>(LENS_GRID - 1)));
        if any(high < vec2<i32>(0)) || any(low >= vec2<i32>(LENS_GRID)) {
            cells = vec4<i32>(1, 1, 0, 0);
        }
    }
    return PixelSamples(q, (pixel.y * params.width + pixel.x), cells);
}

// The samples of grid row `cy`, columns x0..=x1, within this chunk (the row's cells are
// contiguous in the sorted pattern).
fn row_samples(cy: i32, cells: vec4<i32>) -> vec2<u32> {
    let first = cell_starts[u32(cy * LENS_GRID + cells.x)];
    let last = cell_starts[u32(cy * LENS_GRID + cells.z + 1)];
    let chunk_end = params.chunk_start + params.chunk_len;
    return vec2<u32>(max(first, params.chunk_start), min(last, chunk_end));
}

@fragment
fn fs_nearest(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let px = pixel_samples(in);
    for (var cy = px.cells.y; cy <= px.cells.w; cy++) {
        let range = row_samples(cy, px.cells);
        for (var k = range.x; k < range.y; k++) {
            let hit = sample_hit(k, px.q, in.sphere);
            if hit.w > 0.0 {
                atomicMax(&nearest[px.first * params.chunk_len + k - params.chunk_start], ~bitcast<u32>(-hit.z));
            }
        }
    }
    return vec4<f32>(0.0);
}

@fragment
fn fs_accumulate(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let px = pixel_samples(in);
    var sum = vec3<f32>(0.0);
    var count = 0u;
    for (var cy = px.cells.y; cy <= px.cells.w; cy++) {
        let range = row_samples(cy, px.cells);
        for (var k = range.x; k < range.y; k++) {
            let hit = sample_hit(k, px.q, in.sphere);
            let slot = px.first * params.chunk_len + k - params.chunk_start;
            if hit.w > 0.0 && atomicLoad(&nearest[slot]) == ~bitcast<u32>(-hit.z) {
                let origin = vec3<f32>(lens_pattern[k] * view.aperture_radius, 0.0);
                let normal = (hit.xyz - in.sphere.xyz) / in.sphere.w;
                sum += shade(in.albedo, normal, normalize(origin - hit.xyz), view.shading);
                count += 1u;
            }
        }
    }
    if count > 0u {
        let base = px.first * 4u;
        atomicAdd(&sums[base], u32(sum.r * FIXED + 0.5));
        atomicAdd(&sums[base + 1u], u32(sum.g * FIXED + 0.5));
        atomicAdd(&sums[base + 2u], u32(sum.b * FIXED + 0.5));
        atomicAdd(&sums[base + 3u], count);
    }
    return vec4<f32>(0.0);
}
