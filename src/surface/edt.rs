//! The exact Euclidean distance transform of a grid (Felzenszwalb and Huttenlocher 2012,
//! "Distance transforms of sampled functions"): per grid point the squared distance, in grid
//! steps, to the nearest marked point and which point that is, by three passes of the 1D
//! transform d(q) = min_p ((q - p)² + f(p)), the lower envelope of parabolas rooted at the
//! points, one along each axis. Linear in the points.

/// What a transform gives: per grid point (x fastest, then y, then z) the squared distance in
/// grid steps to the nearest marked point, and that point's index (`u32::MAX`: none marked).
pub struct DistanceTransform {
    /// Squared distances, grid steps².
    pub squared: Vec<f32>,
    /// The nearest marked point's index.
    pub nearest: Vec<u32>,
}

/// The transform of the grid of `dims` whose points `marked` says are marked.
pub fn distance_transform(dims: [usize; 3], marked: impl Fn(usize) -> bool) -> DistanceTransform {
    let count = dims[0] * dims[1] * dims[2];
    let mut squared: Vec<f32> = (0..count).map(|i| if marked(i) { 0.0 } else { f32::INFINITY }).collect();
    let mut nearest: Vec<u32> = (0..count).map(|i| if squared[i] == 0.0 { i as u32 } else { u32::MAX }).collect();
    let strides = [1, dims[0], dims[0] * dims[1]];
    let longest = dims.into_iter().max().unwrap_or(0);
    let mut line = Line::new(longest);
    for axis in 0..3 {
        let (n, stride) = (dims[axis], strides[axis]);
        // Every line along `axis`: its first point runs over the grid with that axis at 0.
        let [a, b] = [(axis + 1) % 3, (axis + 2) % 3];
        let starts = (0..dims[b]).flat_map(|j| (0..dims[a]).map(move |i| i * strides[a] + j * strides[b]));
        for start in starts {
            line.transform(n, |q| squared[start + q * stride]);
            // The root along this line carries the nearest point of the passes before.
            for q in 0..n {
                let (value, from) = line.values[q];
                line.out[q] = (value, nearest[start + from * stride]);
            }
            for q in 0..n {
                let (value, source) = line.out[q];
                squared[start + q * stride] = value;
                nearest[start + q * stride] = if value.is_finite() { source } else { u32::MAX };
            }
        }
    }
    DistanceTransform { squared, nearest }
}

/// The 1D transform's buffers, reused from line to line.
struct Line {
    f: Vec<f32>,
    /// The parabolas of the lower envelope (their roots) and where each begins to be lowest.
    roots: Vec<usize>,
    starts: Vec<f32>,
    /// Per point: the envelope's value and root.
    values: Vec<(f32, usize)>,
    out: Vec<(f32, u32)>,
}

impl Line {
    fn new(length: usize) -> Line {
        Line {
            f: vec![0.0; length],
            roots: vec![0; length],
            starts: vec![0.0; length + 1],
            values: vec![(0.0, 0); length],
            out: vec![(0.0, 0); length],
        }
    }

    /// The lower envelope of the parabolas (q - p)² + f(p) over the points with finite f.
    fn transform(&mut self, n: usize, f: impl Fn(usize) -> f32) {
        for q in 0..n {
            self.f[q] = f(q);
        }
        let mut k: isize = -1;
        for q in 0..n {
            let fq = self.f[q];
            if !fq.is_finite() {
                continue;
            }
            // Where parabola q comes below the envelope's last one, s; drop those it covers.
            let mut s = f32::NEG_INFINITY;
            while k >= 0 {
                let p = self.roots[k as usize];
                let (qf, pf) = (q as f32, p as f32);
                s = ((fq + qf * qf) - (self.f[p] + pf * pf)) / (2.0 * (qf - pf));
                if s <= self.starts[k as usize] {
                    k -= 1;
                    s = f32::NEG_INFINITY;
                } else {
                    break;
                }
            }
            k += 1;
            self.roots[k as usize] = q;
            self.starts[k as usize] = s;
            self.starts[k as usize + 1] = f32::INFINITY;
        }
        if k < 0 {
            self.values[..n].fill((f32::INFINITY, 0));
            return;
        }
        let mut j = 0;
        for q in 0..n {
            while self.starts[j + 1] < q as f32 {
                j += 1;
            }
            let p = self.roots[j];
            let offset = q as f32 - p as f32;
            self.values[q] = (offset * offset + self.f[p], p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transform_is_the_brute_force_nearest_marked_point() {
        let dims = [13, 7, 9];
        let count = dims[0] * dims[1] * dims[2];
        // A scattered, deterministic set of marked points.
        let marked = |i: usize| (i.wrapping_mul(2654435761) >> 7).is_multiple_of(29);
        let t = distance_transform(dims, marked);
        let at = |i: usize| [i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])];
        let points: Vec<usize> = (0..count).filter(|&i| marked(i)).collect();
        assert!(points.len() > 5);
        for i in 0..count {
            let a = at(i);
            let best = points
                .iter()
                .map(|&p| {
                    let b = at(p);
                    (0..3).map(|k| (a[k] as f32 - b[k] as f32).powi(2)).sum::<f32>()
                })
                .fold(f32::INFINITY, f32::min);
            assert_eq!(t.squared[i], best, "point {a:?}");
            let b = at(t.nearest[i] as usize);
            let d: f32 = (0..3).map(|k| (a[k] as f32 - b[k] as f32).powi(2)).sum();
            assert!(marked(t.nearest[i] as usize) && d == best, "its nearest point {b:?}");
        }
        let none = distance_transform([4, 3, 2], |_| false);
        assert!(none.squared.iter().all(|d| d.is_infinite()) && none.nearest.iter().all(|&n| n == u32::MAX));
    }
}
