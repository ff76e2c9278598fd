// Coverage's coarse shells (docs/method.md "Coarse shells"): the primitives blurred past a few
// pixels, drawn at a lower resolution into their own premultiplied layer, are laid onto the
// view with "over", filtered up bilinearly. The vertex stage is Bevy's fullscreen triangle, its
// uv across the view's viewport; the pipeline's depth test puts a far layer behind every core
// (the triangle lies on the far plane) and a near one over everything. It is drawn in the
// view's pass between the atom draws, whose groups 0 to 2 stay bound: the layer is group 3.

@group(3) @binding(0) var coarse_layer: texture_2d<f32>;
@group(3) @binding(1) var coarse_sampler: sampler;

@fragment
fn fs_composite(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return textureSample(coarse_layer, coarse_sampler, uv);
}
