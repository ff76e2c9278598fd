// The accumulation reference (docs/method.md "The reference"): each lens sample's sharp
// render is added to a running sum in linear colour (fs_accumulate, ping-ponging between two
// 32-bit float textures, which cannot be blended), and the mean is written to the view
// (fs_resolve).
// The vertex stage is Bevy's fullscreen triangle; only the pixel position is read here.

// The running sum so far (fs_accumulate), or the final sum (fs_resolve).
@group(0) @binding(0) var sum_texture: texture_2d<f32>;
// The lens sample just rendered (fs_accumulate only).
@group(0) @binding(1) var sample_texture: texture_2d<f32>;
// Keep in sync with `GpuResolveParams` in src/render/gpu_types.rs.
struct ResolveParams {
    // Lens samples in the sum.
    samples: f32,
    // Scalars, not a vec3 (which would align to 16 and make the struct 32 bytes).
    padding_0: f32,
    padding_1: f32,
    padding_2: f32,
}

// How to turn the sum into the mean (fs_resolve).
@group(0) @binding(2) var<uniform> resolve: ResolveParams;

@fragment
fn fs_accumulate(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(floor(position.xy));
    return textureLoad(sum_texture, p, 0) + textureLoad(sample_texture, p, 0);
}

@fragment
fn fs_resolve(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(floor(position.xy));
    return textureLoad(sum_texture, p, 0) / max(resolve.samples, 1.0);
}
