// The lens-mask resolve (lens_mask.wgsl): the mean over the N lens samples of each pixel, the
// samples that hit no atom showing the background, as the reference's cleared sample images do.
// The vertex stage is Bevy's fullscreen triangle.

#import molfocus::lens_mask_params::{MaskParams, FIXED}

@group(0) @binding(0) var<uniform> params: MaskParams;
// Per pixel: colour sums in 1/65536 and the number of samples that hit an atom.
@group(0) @binding(1) var<storage, read> sums: array<u32>;


@fragment
fn fs_composite(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(floor(position.xy));
    let base = (pixel.y * params.width + pixel.x) * 4u;
    let sum = vec3<f32>(f32(sums[base]), f32(sums[base + 1u]), f32(sums[base + 2u])) / FIXED;
    let missed = f32(params.total) - f32(sums[base + 3u]);
    return vec4<f32>((sum + params.background.rgb * missed) / f32(params.total), 1.0);
}
