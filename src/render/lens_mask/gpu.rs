//! The lens-mask mode's GPU layouts, and the sizes its shaders share with Rust (handed to its
//! pipelines as shader defs, so that each is defined once).

use crate::optics::MAX_LENS_MASK_SAMPLES;
use crate::optics::lens_pattern::LENS_GRID;
use bevy::math::Vec4;
use bevy::render::render_resource::ShaderType;
use bevy::shader::ShaderDefVal;

/// The lens-mask mode's view. Keep in sync with `MaskParams` in lens_mask_params.wgsl.
#[derive(ShaderType, Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuMaskParams {
    /// Viewport width, pixels.
    pub width: u32,
    /// Viewport height, pixels.
    pub height: u32,
    /// Lens samples N.
    pub samples: u32,
    /// Mask words per fragment, N / 32 rounded up.
    pub words: u32,
    /// Fragment nodes in the pool.
    pub capacity: u32,
    /// Lens points on the pattern's convex hull.
    pub hull: u32,
    /// The first pixel row of the band drawn in this pass.
    pub band_top: u32,
    /// 1: each lens sample looks through its own point of the pixel (antialiasing).
    pub jitter: u32,
    /// The background colour, linear.
    pub background: Vec4,
}

/// The lens-mask mode's counters (`counters` in lens_mask.wgsl and
/// lens_mask_resolve.wgsl, an array of atomic words indexed by each field's word: the shader
/// defs `LENS_MASK_STAT_*` of [`lens_mask_counter_words`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuLensMaskCounters {
    /// Nodes taken from the pool (it runs past the capacity when fragments are lost).
    pub nodes: u32,
    /// Pixels where lost fragments were composited with scalar coverage.
    pub degraded_pixels: u32,
    /// Fragments that found the pool spent.
    pub lost_fragments: u32,
    /// Fragments listed.
    pub fragments: u32,
    /// The longest list of one pixel.
    pub longest_list: u32,
}

const _: () = assert!(size_of::<GpuLensMaskCounters>() == 20);

/// The word of each counter, as the shaders index `counters`.
pub fn lens_mask_counter_words() -> [(&'static str, u32); 5] {
    let word = |offset: usize| (offset / size_of::<u32>()) as u32;
    [
        ("LENS_MASK_STAT_NODES", word(std::mem::offset_of!(GpuLensMaskCounters, nodes))),
        ("LENS_MASK_STAT_DEGRADED_PIXELS", word(std::mem::offset_of!(GpuLensMaskCounters, degraded_pixels))),
        ("LENS_MASK_STAT_LOST_FRAGMENTS", word(std::mem::offset_of!(GpuLensMaskCounters, lost_fragments))),
        ("LENS_MASK_STAT_FRAGMENTS", word(std::mem::offset_of!(GpuLensMaskCounters, fragments))),
        ("LENS_MASK_STAT_LONGEST_LIST", word(std::mem::offset_of!(GpuLensMaskCounters, longest_list))),
    ]
}

/// The lens-mask shaders' own defs: the mask's size, the lens grid, the counters' words.
pub fn lens_mask_shader_defs() -> Vec<ShaderDefVal> {
    let mut defs = vec![
        ShaderDefVal::UInt("LENS_MASK_MAX_SAMPLES".into(), MAX_LENS_MASK_SAMPLES),
        ShaderDefVal::UInt("LENS_MASK_MAX_WORDS".into(), MAX_LENS_MASK_SAMPLES / 32),
        ShaderDefVal::UInt("LENS_MASK_GRID".into(), LENS_GRID as u32),
    ];
    defs.extend(lens_mask_counter_words().map(|(name, word)| ShaderDefVal::UInt(name.into(), word)));
    defs
}
