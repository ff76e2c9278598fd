// The parameters of one chunk of lens samples of the lens-mask mode, shared by its atom passes
// (lens_mask.wgsl) and its resolve (lens_mask_composite.wgsl).
#define_import_path molfocus::lens_mask_params

// Keep in sync with `GpuMaskParams` in src/render/gpu_types.rs.
struct MaskParams {
    // Viewport width in pixels, first sample of this chunk, samples in this chunk, samples in all.
    width: u32,
    chunk_start: u32,
    chunk_len: u32,
    total: u32,
    background: vec4<f32>,
}

// Colour sums are kept in units of 1/FIXED.
const FIXED: f32 = 65536.0;
