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

// Keep in sync with `GpuMaskParams` in src/render/lens_mask.rs.
struct MaskParams {
    // Viewport width in pixels, first sample of this chunk, samples in this chunk, samples in all.
    width: u32,
    chunk_start: u32,
    chunk_len: u32,
    total: u32,
    background: vec4<f32>,
}

@group(2) @binding(0) var<uniform> params: MaskParams;
// The lens pattern: N points of the unit disc (scaled by the aperture radius), the
// reference's own.
@group(2) @binding(1) var<storage, read> lens_pattern: array<vec2<f32>>;
// Per pixel and chunk sample: inverted bits of the nearest hit depth (0: none yet).
@group(2) @binding(2) var<storage, read_write> nearest: array<atomic<u32>>;
// Per pixel: colour sums in 1/65536 and the number of samples that hit an atom.
@group(2) @binding(3) var<storage, read_write> sums: array<atomic<u32>>;

const FIXED: f32 = 65536.0;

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
}

fn pixel_samples(in: ImpostorVertex) -> PixelSamples {
    let ray = pixel_ray(in);
    let q = ray.dir * (view.focus_distance / -ray.dir.z);
    let pixel = vec2<u32>(floor(in.clip_position.xy));
    return PixelSamples(q, (pixel.y * params.width + pixel.x));
}

@fragment
fn fs_nearest(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let px = pixel_samples(in);
    for (var k = 0u; k < params.chunk_len; k++) {
        let hit = sample_hit(params.chunk_start + k, px.q, in.sphere);
        if hit.w > 0.0 {
            atomicMax(&nearest[px.first * params.chunk_len + k], ~bitcast<u32>(-hit.z));
        }
    }
    return vec4<f32>(0.0);
}

@fragment
fn fs_accumulate(in: ImpostorVertex) -> @location(0) vec4<f32> {
    let px = pixel_samples(in);
    var sum = vec3<f32>(0.0);
    var count = 0u;
    for (var k = 0u; k < params.chunk_len; k++) {
        let hit = sample_hit(params.chunk_start + k, px.q, in.sphere);
        if hit.w > 0.0 && atomicLoad(&nearest[px.first * params.chunk_len + k]) == ~bitcast<u32>(-hit.z) {
            let origin = vec3<f32>(lens_pattern[params.chunk_start + k] * view.aperture_radius, 0.0);
            let normal = (hit.xyz - in.sphere.xyz) / in.sphere.w;
            sum += shade(in.albedo, normal, normalize(origin - hit.xyz), view.shading);
            count += 1u;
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
