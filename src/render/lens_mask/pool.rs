//! How much memory a lens-mask view takes: its node pool and the rows of a band that fill it,
//! from the view's size, its samples, its budget and the device's binding limit. Plain Rust.

use glam::UVec2;

/// The node pool's memory at most, all its buffers together.
pub const POOL_BYTES: u64 = 512 << 20;

/// The node pool of a view: how many nodes, and the rows of a band that fills it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pool {
    pub capacity: u32,
    pub band_rows: u32,
}

/// `lost` in the shaders: three colour sums and a sample count.
pub const LOST_BYTES_PER_PIXEL: u64 = 16;

/// Mask words per fragment for `samples` lens samples.
pub fn mask_words(samples: u32) -> u32 {
    samples.div_ceil(32)
}

pub fn pool_for(size: UVec2, samples: u32, budget: u32, max_binding: u64) -> Pool {
    let words = mask_words(samples) as u64;
    let node_bytes = 8 + 4 * words;
    let wanted = size.x as u64 * size.y as u64 * budget.max(1) as u64;
    // Links are 8 bytes a node, masks 4 a word: the larger binding limits the pool.
    let capacity = wanted.min(max_binding / 8.max(4 * words)).min(POOL_BYTES / node_bytes).min(u32::MAX as u64 - 1);
    // Rows whose budget fits the pool, and whose per-pixel buffers (`lost`, 16 bytes a pixel)
    // fit a binding; at least one.
    let band_rows = (capacity / (size.x as u64 * budget.max(1) as u64))
        .min(max_binding / (size.x as u64 * LOST_BYTES_PER_PIXEL))
        .clamp(1, size.y as u64);
    Pool { capacity: capacity.max(1) as u32, band_rows: band_rows as u32 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_fits_the_limits_and_bands_share_it() {
        let hd = UVec2::new(1280, 720);
        let limit = 128 << 20;
        // 64 samples: 16 bytes a node; the whole view fits.
        assert_eq!(pool_for(hd, 64, 16, limit), Pool { capacity: 1280 * 720 * 16, band_rows: 720 });
        // The links' binding limit (16 Mi nodes of 8 bytes) bounds the pool: bands.
        assert_eq!(pool_for(hd, 64, 24, limit), Pool { capacity: 16 << 20, band_rows: (16 << 20) / (1280 * 24) });
        let uhd = pool_for(UVec2::new(3840, 2160), 64, 16, limit);
        assert_eq!(uhd, Pool { capacity: 16 << 20, band_rows: (16 << 20) / (3840 * 16) });
        // 256 samples: the masks' limit (32 bytes a node) bounds it.
        assert_eq!(pool_for(hd, 256, 16, limit).capacity, 4 << 20);
        // The per-pixel buffers of a band fit a binding too (16 bytes a pixel).
        assert_eq!(pool_for(UVec2::new(16384, 16384), 64, 1, limit).band_rows, 512);
        // Never an empty band, whatever the view.
        assert_eq!(pool_for(UVec2::new(16384, 16384), 256, 4096, limit).band_rows, 1);
    }
}
