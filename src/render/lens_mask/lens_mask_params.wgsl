// What the two passes of the lens-mask mode share (lens_mask.wgsl builds per-pixel fragment
// lists, lens_mask_resolve.wgsl resolves them): their parameters and the ray of one lens
// sample. For the pixel whose pinhole ray meets the focal plane (depth z_f) at q, lens sample k
// at lens point p_k (view space, z = 0) sees along the ray from p_k through q: the ray the
// accumulation reference (docs/method.md "The reference") casts for that pixel with its sheared
// sample camera.
#define_import_path molfocus::lens_mask_params

// Keep in sync with `GpuMaskParams` in src/render/gpu_types.rs.
struct MaskParams {
    // Viewport size in pixels, lens samples N, mask words per fragment (N / 32 rounded up),
    // fragment nodes in the pool, the lens points on the pattern's convex hull (stored after
    // the N points), the first row of the band being drawn (the per-pixel buffers hold a
    // band), and 1 when each sample looks through its own point of the pixel (antialiasing;
    // its offset in pixels is stored after the hull, `jitter_slot`).
    width: u32,
    height: u32,
    samples: u32,
    words: u32,
    capacity: u32,
    hull: u32,
    band_top: u32,
    jitter: u32,
    background: vec4<f32>,
}

// Where in the lens pattern buffer sample k's pixel offset is.
fn jitter_slot(params: MaskParams, k: u32) -> u32 {
    return params.samples + params.hull + k;
}

// Where the pinhole ray through framebuffer position `position` meets the focal plane (view
// space), under the perspective `clip_from_view`: ndc = P00 x / -z - P20 (and the same in y).
fn focal_point(params: MaskParams, clip_from_view: mat4x4<f32>, focus_distance: f32, position: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(f32(params.width), f32(params.height));
    let ndc = vec2<f32>(position.x / size.x * 2.0 - 1.0, 1.0 - position.y / size.y * 2.0);
    let p = clip_from_view;
    let slope = vec2<f32>((ndc.x + p[2][0]) / p[0][0], (ndc.y + p[2][1]) / p[1][1]);
    return vec3<f32>(slope, -1.0) * focus_distance;
}

// Half a pixel's diagonal at view depth z (Å): how far a jittered ray strays from the pixel
// centre's there.
fn jitter_reach(params: MaskParams, clip_from_view: mat4x4<f32>, z: f32) -> f32 {
    let per_pixel = max(2.0 / (f32(params.width) * clip_from_view[0][0]), 2.0 / (f32(params.height) * clip_from_view[1][1]));
    return 0.7072 * per_pixel * z;
}

// The `lost` colour sums are kept in units of 1/LOST_FIXED.
const LOST_FIXED: f32 = 256.0;

// Index of a pixel (framebuffer position) in the per-pixel buffers, which hold one band.
fn band_pixel(params: MaskParams, position: vec2<f32>) -> u32 {
    let pixel = vec2<u32>(floor(position));
    return (pixel.y - params.band_top) * params.width + pixel.x;
}

// The most mask words a fragment carries (MAX_LENS_MASK_SAMPLES / 32, from src/optics/dof_mode.rs).
const MAX_WORDS: u32 = #{LENS_MASK_MAX_WORDS}u;
// The words of `counters`: the fields of `GpuLensMaskCounters` (src/render/gpu_types.rs), as
// shader defs from their offsets.
const STAT_NODES: u32 = #{LENS_MASK_STAT_NODES}u;
const STAT_DEGRADED_PIXELS: u32 = #{LENS_MASK_STAT_DEGRADED_PIXELS}u;
const STAT_LOST_FRAGMENTS: u32 = #{LENS_MASK_STAT_LOST_FRAGMENTS}u;
const STAT_FRAGMENTS: u32 = #{LENS_MASK_STAT_FRAGMENTS}u;
const STAT_LONGEST_LIST: u32 = #{LENS_MASK_STAT_LONGEST_LIST}u;

// The lens point of sample k (its origin, z = 0) and the ray from it through q (not unit).
struct SampleRay {
    origin: vec3<f32>,
    dir: vec3<f32>,
}

fn sample_ray(lens_point: vec2<f32>, aperture_radius: f32, q: vec3<f32>) -> SampleRay {
    let origin = vec3<f32>(lens_point * aperture_radius, 0.0);
    return SampleRay(origin, q - origin);
}
