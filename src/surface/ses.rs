//! The solvent-excluded surface (Richards 1977; Connolly 1983): what a probe sphere of radius
//! p rolling over the atoms' van der Waals spheres (radius r_i) cannot reach. Its inside is the
//! points at least p from every probe centre the solvent can take, which are the points outside
//! the solvent-accessible volume U = ∪ B(c_i, r_i + p); so its signed distance field is
//! f(x) = p - d(x), d(x) the distance from x to the outside of U (EDTSurf's construction:
//! Xu and Zhang 2009). Outside U, f(x) = p + s(x), s(x) = min_i (|x - c_i| - r_i - p), the exact
//! distance to U from outside. Inside U, d(x) comes from the exact distance transform of the
//! grid points outside U ([`super::edt`]), refined between grid points: for the nearest such
//! point y, the segment from x to y leaves U at least s(y) before y, so d(x) <= |x - y| - s(y);
//! and x lies r_i + p - |x - c_i| deep in each ball, so d(x) >= -s(x). Near the surface the
//! tightest upper bound over the outside points around y is taken (it is exact for a point on
//! the normal to the nearest boundary point), never below the lower. The probe rolls over the outside: the points outside U that it cannot reach from
//! there (a cavity closed by the accessible spheres) are inside, as the grid's 6-connected flood
//! from its border finds them. Re-entrant patches (the probe touching two or three atoms) and
//! pockets come out as they are: nothing is smoothed.

use super::edt::distance_transform;
use super::{SurfaceError, SurfaceField, grid_for};
use glam::{Vec3, Vec4};

/// The solvent-excluded surface of `atoms` (centre, van der Waals radius, Å) for a probe of
/// radius `probe`, on a grid of `spacing`, Å.
pub fn solvent_excluded(atoms: &[Vec4], probe: f32, spacing: f32) -> Result<SurfaceField, SurfaceError> {
    if !(0.0..=10.0).contains(&probe) {
        return Err(SurfaceError::Probe(probe));
    }
    if !(0.1..=5.0).contains(&spacing) {
        return Err(SurfaceError::Resolution(spacing));
    }
    // Two grid steps past the accessible spheres: the points just outside U are in the grid,
    // and s is exact there.
    let pad = probe + 2.0 * spacing;
    let (origin, dims) = grid_for(atoms, pad, spacing)?;
    let count = dims[0] * dims[1] * dims[2];
    // s is exact within two grid steps outside U, where the refinement reads it.
    let cap = 2.0 * spacing;
    let (sas, nearest) = accessible_distance(atoms, probe, spacing, origin, dims, cap);
    let reached = reached_from_border(dims, |i| sas[i] >= 0.0);
    // The reach's own distance from what it cannot reach (`within`), for the points beyond the
    // cap: the field stays a distance (a lower bound) far from the surface, so that rays crossing
    // the grid there (coverage's lens rays) take long steps. The two transforms, one a core.
    let (outside, within) = std::thread::scope(|scope| {
        let within = scope.spawn(|| distance_transform(dims, |i| !reached[i]));
        let outside = distance_transform(dims, |i| reached[i]);
        (outside, within.join().expect("the transform does not panic"))
    });
    let coordinates = |i: usize| [i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])];
    let point = |c: [usize; 3]| origin + spacing * Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
    let value = |i: usize| {
        if reached[i] {
            // The unreached point nearest lies within a grid step of the accessible surface.
            let far = (within.squared[i].sqrt() - 1.0) * spacing;
            return probe + if sas[i] < cap { sas[i] } else { far.max(cap) };
        }
        let y = outside.nearest[i];
        if y == u32::MAX {
            return probe + sas[i];
        }
        let (x, lower) = (point(coordinates(i)), -sas[i]);
        let y = coordinates(y as usize);
        let bound = |j: usize, p: Vec3| p.distance(x) - sas[j];
        let mut upper = bound(index(dims, y), point(y));
        // Near the surface, the tightest of the bounds from the reached points around y: one
        // of them lies close to the normal through the nearest boundary point.
        if (probe - upper.max(lower)).abs() < NEAR * spacing {
            for (j, c) in around(dims, y) {
                if reached[j] {
                    upper = upper.min(bound(j, point(c)));
                }
            }
            // Where the nearest boundary point is an edge or a corner of U (the probe touching
            // two atoms, or three), the points outside lie in a wedge there and their bounds
            // stay above d: the edges' and corners' own points are exact.
            let (near, count) = nearby_atoms(dims, y, &nearest, atoms, probe);
            if count > 1 {
                upper = upper.min(nearest_edge_or_corner(x, &near[..count]));
            }
        }
        probe - upper.max(lower)
    };
    // The points in slabs, one a thread.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(8);
    let mut values = vec![0.0f32; count];
    let slab = count.div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        for (k, chunk) in values.chunks_mut(slab).enumerate() {
            let value = &value;
            scope.spawn(move || {
                for (offset, v) in chunk.iter_mut().enumerate() {
                    *v = value(k * slab + offset);
                }
            });
        }
    });
    // Each point's colour comes from the atom of the surface nearest it: an inside point's
    // from the reached point nearest, a far point's from the unreached one nearest.
    let surface_atom = |i: usize| {
        let own = nearest[i];
        let across = if reached[i] { within.nearest[i] } else { outside.nearest[i] };
        if own != u32::MAX && reached[i] {
            return own;
        }
        match across {
            u32::MAX => own,
            j => nearest[j as usize],
        }
    };
    let colours = (0..count).map(surface_atom).collect();
    Ok(SurfaceField { origin, spacing, dims, values, nearest: colours })
}

/// How near the surface, in grid steps, the distance is refined over the points around the
/// nearest outside point.
const NEAR: f32 = 2.0;

/// How far around a point, in grid steps, the refinement looks.
const AROUND: usize = 1;

fn index(dims: [usize; 3], c: [usize; 3]) -> usize {
    c[0] + dims[0] * (c[1] + dims[1] * c[2])
}

/// The grid points within `AROUND` steps of point `c` along each axis, with their coordinates.
fn around(dims: [usize; 3], c: [usize; 3]) -> impl Iterator<Item = (usize, [usize; 3])> {
    let range = move |a: usize| c[a].saturating_sub(AROUND)..=(c[a] + AROUND).min(dims[a] - 1);
    range(2).flat_map(move |z| range(1).flat_map(move |y| range(0).map(move |x| (index(dims, [x, y, z]), [x, y, z]))))
}

/// The distinct atoms (as accessible spheres: centre, r + p) nearest the points around point
/// `c`, at most eight.
fn nearby_atoms(dims: [usize; 3], c: [usize; 3], nearest: &[u32], atoms: &[Vec4], probe: f32) -> ([Vec4; 8], usize) {
    // No allocation: this runs for every grid point near the surface.
    let (mut found, mut count) = ([u32::MAX; 8], 0);
    for (j, _) in around(dims, c) {
        let a = nearest[j];
        if a != u32::MAX && count < found.len() && !found[..count].contains(&a) {
            found[count] = a;
            count += 1;
        }
    }
    let spheres = found.map(|a| atoms.get(a as usize).map_or(Vec4::ZERO, |s| *s + Vec4::new(0.0, 0.0, 0.0, probe)));
    (spheres, count)
}

/// The distance from x to the nearest point of the edges (two spheres' circles) and corners
/// (three spheres' meeting points) of the union of `spheres` that no other of them buries
/// (infinite where there is none).
fn nearest_edge_or_corner(x: Vec3, spheres: &[Vec4]) -> f32 {
    let exposed = |w: Vec3| spheres.iter().all(|s| w.distance(s.truncate()) >= s.w * (1.0 - 1.0e-4));
    let mut best = f32::INFINITY;
    for (i, a) in spheres.iter().enumerate() {
        for (j, b) in spheres.iter().enumerate().skip(i + 1) {
            if let Some(w) = nearest_on_circle(x, *a, *b).filter(|w| exposed(*w)) {
                best = best.min(x.distance(w));
            }
            for c in &spheres[j + 1..] {
                for w in meeting_points(*a, *b, *c).into_iter().flatten().filter(|w| exposed(*w)) {
                    best = best.min(x.distance(w));
                }
            }
        }
    }
    best
}

/// The circle where spheres a and b (centre, radius) meet, if they do: its centre, axis and
/// radius (the radical plane at t = (L² + R_a² - R_b²) / 2L from a along the line of centres).
fn circle(a: Vec4, b: Vec4) -> Option<(Vec3, Vec3, f32)> {
    let along = b.truncate() - a.truncate();
    let l = along.length();
    if l >= a.w + b.w || l <= (a.w - b.w).abs() {
        return None;
    }
    let n = along / l;
    let t = (l * l + a.w * a.w - b.w * b.w) / (2.0 * l);
    Some((a.truncate() + n * t, n, (a.w * a.w - t * t).max(0.0).sqrt()))
}

/// The point of that circle nearest x.
fn nearest_on_circle(x: Vec3, a: Vec4, b: Vec4) -> Option<Vec3> {
    let (m, n, rho) = circle(a, b)?;
    let across = (x - m) - n * (x - m).dot(n);
    let direction = across.try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
    Some(m + direction * rho)
}

/// The points where spheres a, b and c meet (trilateration in the frame of their centres),
/// none, or two.
fn meeting_points(a: Vec4, b: Vec4, c: Vec4) -> [Option<Vec3>; 2] {
    let (pa, pb, pc) = (a.truncate(), b.truncate(), c.truncate());
    let d = pa.distance(pb);
    let Some(ex) = (pb - pa).try_normalize() else { return [None; 2] };
    let i = ex.dot(pc - pa);
    let Some(ey) = (pc - pa - ex * i).try_normalize() else { return [None; 2] };
    let j = ey.dot(pc - pa);
    let ez = ex.cross(ey);
    let u = (a.w * a.w - b.w * b.w + d * d) / (2.0 * d);
    let v = (a.w * a.w - c.w * c.w + i * i + j * j) / (2.0 * j) - i / j * u;
    let h2 = a.w * a.w - u * u - v * v;
    if h2 < 0.0 {
        return [None; 2];
    }
    let base = pa + ex * u + ey * v;
    let h = h2.sqrt();
    [Some(base + ez * h), Some(base - ez * h)]
}

/// The grid points that `open` says are open and that a 6-connected path of open points joins
/// to the grid's border.
fn reached_from_border(dims: [usize; 3], open: impl Fn(usize) -> bool) -> Vec<bool> {
    let count = dims[0] * dims[1] * dims[2];
    let strides = [1, dims[0], dims[0] * dims[1]];
    // The border's points, each reached if open; the flood spreads from them through the
    // inner points only, whose six neighbours all lie in the grid.
    let mut inner = vec![false; count];
    let mut reached = vec![false; count];
    let mut stack = Vec::new();
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let i = x + strides[1] * y + strides[2] * z;
                let border = x == 0 || y == 0 || z == 0 || x + 1 == dims[0] || y + 1 == dims[1] || z + 1 == dims[2];
                inner[i] = !border;
                if border && open(i) {
                    reached[i] = true;
                    stack.push(i);
                }
            }
        }
    }
    let steps = [1, dims[0], dims[0] * dims[1]];
    while let Some(i) = stack.pop() {
        for step in steps {
            for j in [i.wrapping_sub(step), i + step] {
                // A border point's neighbours across the border do not exist: only inner
                // points are entered from a border point, and from an inner point all are.
                if j < count && !reached[j] && (inner[i] || inner[j]) && open(j) {
                    reached[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    reached
}

/// Per grid point s(x) = min_i (|x - c_i| - r_i - p) over the atoms whose accessible sphere
/// lies within `cap` of it (`cap` where none does, a bound), and that atom. The grid in slabs
/// along z, one a thread, each stamping the atoms that reach it in the same order (the same
/// result as one thread's).
fn accessible_distance(
    atoms: &[Vec4],
    probe: f32,
    spacing: f32,
    origin: Vec3,
    dims: [usize; 3],
    cap: f32,
) -> (Vec<f32>, Vec<u32>) {
    let count = dims[0] * dims[1] * dims[2];
    let (mut sas, mut nearest) = (vec![cap; count], vec![u32::MAX; count]);
    let plane = dims[0] * dims[1];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(8);
    let slab = dims[2].div_ceil(threads).max(1) * plane;
    std::thread::scope(|scope| {
        for (k, (sas, nearest)) in sas.chunks_mut(slab).zip(nearest.chunks_mut(slab)).enumerate() {
            let planes = (k * slab / plane)..(k * slab + sas.len()) / plane;
            scope.spawn(move || {
                for (a, atom) in atoms.iter().enumerate() {
                    let (centre, radius) = (atom.truncate(), atom.w + probe);
                    let reach = radius + cap;
                    let low = ((centre - reach - origin) / spacing).floor().max(Vec3::ZERO);
                    let high = ((centre + reach - origin) / spacing).ceil();
                    let top = |axis: usize, v: f32| (v as usize).min(dims[axis] - 1);
                    let (x0, y0) = (low.x as usize, low.y as usize);
                    let (x1, y1) = (top(0, high.x), top(1, high.y));
                    let (z0, z1) = ((low.z as usize).max(planes.start), (top(2, high.z) + 1).min(planes.end));
                    for z in z0..z1 {
                        for y in y0..=y1 {
                            let row = dims[0] * (y + dims[1] * (z - planes.start));
                            let p = origin + spacing * Vec3::new(0.0, y as f32, z as f32);
                            let d2 = (p.y - centre.y).powi(2) + (p.z - centre.z).powi(2);
                            for x in x0..=x1 {
                                let dx = origin.x + spacing * x as f32 - centre.x;
                                // Nearer than the best so far: |x - c| < s + R, compared squared.
                                let within = sas[row + x] + radius;
                                let r2 = dx * dx + d2;
                                if r2 < within * within {
                                    sas[row + x] = r2.sqrt() - radius;
                                    nearest[row + x] = a as u32;
                                }
                            }
                        }
                    }
                }
            });
        }
    });
    (sas, nearest)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where the field first crosses zero along the ray from `from` in `dir`, Å along it.
    fn crossing(field: &SurfaceField, from: Vec3, dir: Vec3) -> f32 {
        let step = 0.005;
        let mut t = 0.0;
        let mut last = field.at(from).unwrap();
        loop {
            t += step;
            let Some(v) = field.at(from + dir * t) else { panic!("no crossing") };
            if (last < 0.0) != (v < 0.0) {
                return t - step * v / (v - last);
            }
            last = v;
        }
    }

    #[test]
    fn a_lone_atom_is_its_sphere() {
        let atom = Vec4::new(1.0, -2.0, 0.5, 1.7);
        for spacing in [0.25, 0.5] {
            let field = solvent_excluded(&[atom], 1.4, spacing).unwrap();
            for dir in [Vec3::X, Vec3::new(0.3, -0.5, 0.8).normalize()] {
                let r = crossing(&field, atom.truncate(), dir);
                assert!((r - 1.7).abs() < 0.05 * spacing / 0.25, "{spacing} Å: {r}");
            }
        }
    }

    #[test]
    fn two_atoms_close_their_gap_with_the_probes_torus() {
        // Atoms at ±1.5 along x, r 1.7, probe 1.4: the probe rolls on the circle of radius
        // sqrt(3.1² - 1.5²) about the x axis in the middle plane, so the surface meets that
        // plane sqrt(3.1² - 1.5²) - 1.4 from the axis, inside the spheres' own 2.36.
        let atoms = [Vec4::new(-1.5, 0.0, 0.0, 1.7), Vec4::new(1.5, 0.0, 0.0, 1.7)];
        let saddle = (3.1f32 * 3.1 - 1.5 * 1.5).sqrt() - 1.4;
        for (spacing, tolerance) in [(0.25, 0.06), (0.5, 0.12)] {
            let field = solvent_excluded(&atoms, 1.4, spacing).unwrap();
            for dir in [Vec3::Y, Vec3::new(0.0, 0.6, 0.8)] {
                let t = crossing(&field, Vec3::ZERO, dir);
                assert!((t - saddle).abs() < tolerance, "{spacing} Å: {t} against {saddle}");
            }
            // The far side of an atom is its own sphere.
            let t = crossing(&field, Vec3::new(1.5, 0.0, 0.0), Vec3::X);
            assert!((t - 1.7).abs() < tolerance, "{t}");
        }
    }

    #[test]
    fn three_atoms_hold_the_probe_that_touches_them_all() {
        // Atoms at the corners of a triangle of side 3.4 (circumradius 3.4 / √3), r 1.7: the
        // probe touching all three sits on the axis at sqrt(3.1² - (3.4 / √3)²), so the surface
        // crosses the axis a probe radius below it (the atoms' own spheres do not reach it).
        let corner = |angle: f32| Vec4::new(angle.cos(), angle.sin(), 0.0, 0.0) * (3.4 / 3f32.sqrt()) + Vec4::W * 1.7;
        let atoms = [0.0f32, 2.094, 4.189].map(corner);
        let height = (3.1f32 * 3.1 - 3.4 * 3.4 / 3.0).sqrt() - 1.4;
        for (spacing, tolerance) in [(0.25, 0.06), (0.5, 0.12)] {
            let field = solvent_excluded(&atoms, 1.4, spacing).unwrap();
            let t = crossing(&field, Vec3::ZERO, Vec3::Z);
            assert!((t - height).abs() < tolerance, "{spacing} Å: {t} against {height}");
        }
    }

    #[test]
    fn a_probe_too_big_for_a_pocket_fills_it() {
        // Six atoms around an empty centre, 3.6 Å from it: a 1.4 Å probe fits there (3.6 - 1.7
        // = 1.9 > 1.4) but cannot get in: along the way out between three neighbours, (1, 1, 1)
        // from the centre, it would come within 2.94 Å of their centres, inside their 3.1 Å.
        let atoms: Vec<Vec4> =
            [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z].map(|d| (d * 3.6).extend(1.7)).to_vec();
        let field = solvent_excluded(&atoms, 1.4, 0.25).unwrap();
        assert!(field.at(Vec3::ZERO).unwrap() < 0.0, "a closed pocket's inside is excluded");
        // A 0.5 Å probe gets in (2.94 > 2.2): the cavity is the solvent's.
        let small = solvent_excluded(&atoms, 0.5, 0.25).unwrap();
        assert!(small.at(Vec3::ZERO).unwrap() > 0.0);
    }

    #[test]
    fn bad_settings_name_what_is_wrong() {
        let atom = [Vec4::new(0.0, 0.0, 0.0, 1.5)];
        assert_eq!(solvent_excluded(&atom, -1.0, 0.5).unwrap_err(), SurfaceError::Probe(-1.0));
        assert_eq!(solvent_excluded(&atom, 1.4, 0.0).unwrap_err(), SurfaceError::Resolution(0.0));
        assert_eq!(solvent_excluded(&[], 1.4, 0.5).unwrap_err(), SurfaceError::NoAtoms);
        let far = [Vec4::new(0.0, 0.0, 0.0, 1.5), Vec4::new(5000.0, 0.0, 5000.0, 1.5)];
        let Err(SurfaceError::TooLarge { coarsest, .. }) = solvent_excluded(&far, 1.4, 0.2) else { panic!() };
        assert!(coarsest > 0.2 && coarsest <= 5.0);
    }
}
