// The lens-mask mode's buffers, declared once for both of its passes (lens_mask.wgsl builds
// the per-pixel fragment lists, lens_mask_resolve.wgsl resolves them); their layout is
// `mask_layout` of `init_lens_mask_pipelines` in src/render/lens_mask/pipeline.rs.
#define_import_path molfocus::lens_mask_bindings

#import molfocus::lens_mask_params::MaskParams

@group(2) @binding(0) var<uniform> params: MaskParams;
// The lens pattern: N points of the unit disc (scaled by the aperture radius), the
// reference's own, sorted into a LENS_GRID x LENS_GRID grid over [-1, 1]^2: the samples of
// cell i are lens_pattern[cell_starts[i]..cell_starts[i + 1]], and bit k of a mask is
// lens_pattern[k].
@group(2) @binding(1) var<storage, read> lens_pattern: array<vec2<f32>>;
@group(2) @binding(2) var<storage, read> cell_starts: array<u32>;
// Per pixel: 1 + the newest node of its list (0: empty).
@group(2) @binding(3) var<storage, read_write> heads: array<atomic<u32>>;
// Per node: 1 + the next node (0: end) and the atom.
@group(2) @binding(4) var<storage, read_write> links: array<vec2<u32>>;
// Per node: `params.words` mask words.
@group(2) @binding(5) var<storage, read_write> masks: array<u32>;
// [0]: nodes taken from the pool (it runs past the capacity when fragments are lost); then the
// `STAT_*` words.
@group(2) @binding(6) var<storage, read_write> counters: array<atomic<u32>>;
// Per pixel: colour sums of lost fragments in 1/LOST_FIXED, and their sample count.
@group(2) @binding(7) var<storage, read_write> lost: array<atomic<u32>>;
