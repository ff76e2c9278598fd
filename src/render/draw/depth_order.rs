//! Back-to-front order of atoms by view depth, for "over" compositing (docs/method.md
//! "Compositing", option 1): an LSD radix sort on the depth's float bits, two 16-bit passes,
//! with buffers kept between frames so a sort allocates nothing.

/// Sorts atom indices by view depth, reusing its buffers from frame to frame.
#[derive(Default)]
pub struct DepthSorter {
    keys: Vec<u32>,
    values: Vec<u32>,
    keys_tmp: Vec<u32>,
    values_tmp: Vec<u32>,
    counts: Vec<u32>,
}

impl DepthSorter {
    /// Indices of `depths` (atoms in index order, then bonds) from the farthest to the nearest.
    /// Depths behind the eye count as 0. The slice is the sorter's own, for the caller to mark.
    pub fn back_to_front(&mut self, depths: impl Iterator<Item = f32>) -> &mut [u32] {
        self.keys.clear();
        self.values.clear();
        // Non-negative floats order like their bits; inverting sorts farthest first.
        self.keys.extend(depths.map(|d| !d.max(0.0).to_bits()));
        let n = self.keys.len();
        self.values.extend(0..n as u32);
        self.keys_tmp.resize(n, 0);
        self.values_tmp.resize(n, 0);
        self.counts.resize(1 << 16, 0);
        for shift in [0u32, 16] {
            self.counts.iter_mut().for_each(|c| *c = 0);
            for &k in &self.keys {
                self.counts[((k >> shift) & 0xFFFF) as usize] += 1;
            }
            let mut sum = 0;
            for c in self.counts.iter_mut() {
                let here = *c;
                *c = sum;
                sum += here;
            }
            for i in 0..n {
                let k = self.keys[i];
                let slot = &mut self.counts[((k >> shift) & 0xFFFF) as usize];
                self.keys_tmp[*slot as usize] = k;
                self.values_tmp[*slot as usize] = self.values[i];
                *slot += 1;
            }
            std::mem::swap(&mut self.keys, &mut self.keys_tmp);
            std::mem::swap(&mut self.values, &mut self.values_tmp);
        }
        &mut self.values
    }

    /// The depths of the last sort's entries, in its order (farthest first; behind the eye 0).
    pub fn sorted_depths(&self) -> impl Iterator<Item = f32> + '_ {
        self.keys.iter().map(|k| f32::from_bits(!k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorts_farthest_first_and_is_stable() {
        let depths = [5.0f32, 120.5, 0.25, 120.5, 3e4, -2.0, 80.0];
        let mut sorter = DepthSorter::default();
        let order = sorter.back_to_front(depths.iter().copied()).to_vec();
        assert_eq!(order, vec![4, 1, 3, 6, 0, 2, 5]);
        let many: Vec<f32> = (0..10_000u32).map(|i| ((i.wrapping_mul(2654435761)) % 100_000) as f32 * 0.01).collect();
        let order = sorter.back_to_front(many.iter().copied()).to_vec();
        assert!(order.windows(2).all(|w| many[w[0] as usize] >= many[w[1] as usize]));
        assert!(sorter.sorted_depths().zip(&order).all(|(d, &i)| d == many[i as usize]));
    }
}
