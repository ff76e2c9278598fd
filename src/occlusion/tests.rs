use super::*;
use glam::DVec3;

/// Unit vector k of n on a Fibonacci lattice, in f64.
fn lattice(k: usize, n: usize) -> DVec3 {
    let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = k as f64 * std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

fn hits_within(origin: DVec3, dir: DVec3, centre: DVec3, radius: f64, reach: f64) -> bool {
    // Ray-sphere: |o + t d - c|² = r², the nearer root in (0, reach).
    let oc = origin - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return false;
    }
    let (t0, t1) = (-b - disc.sqrt(), -b + disc.sqrt());
    t1 > 0.0 && t0 < reach
}

/// The brute-force occlusion of the point `p` (normal `n`) of atom `i`: the cosine-weighted
/// fraction of `rays` hemisphere rays that escape every sphere of `spheres` (the other atoms)
/// within `reach`.
fn brute_force(spheres: &[Vec4], p: DVec3, n: DVec3, reach: f64, rays: usize) -> f64 {
    let (mut seen, mut total) = (0.0, 0.0);
    for k in 0..rays {
        let d = lattice(k, 2 * rays);
        let d = if d.dot(n) < 0.0 { -d } else { d };
        let w = d.dot(n);
        total += w;
        let blocked = spheres.iter().any(|s| hits_within(p, d, s.truncate().as_dvec3(), s.w as f64, reach));
        if !blocked {
            seen += w;
        }
    }
    seen / total
}

fn pearson(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    let (ma, mb) = pairs.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for &(a, b) in pairs {
        ab += (a - ma) * (b - mb);
        aa += (a - ma) * (a - ma);
        bb += (b - mb) * (b - mb);
    }
    ab / (aa * bb).sqrt()
}

#[test]
fn an_isolated_atom_sees_the_whole_sky() {
    let spheres = [Vec4::new(0.0, 0.0, 0.0, 1.7), Vec4::new(20.0, 0.0, 0.0, 1.7)];
    for o in ambient_occlusion(&spheres, 5.0) {
        assert!((o.constant - 1.0).abs() < 1e-5 && o.linear.length() < 1e-5, "{o:?}");
        assert_eq!(o.with_strength(1.0).pack_snorm8(), Occlusion::NONE.pack_snorm8());
    }
}

#[test]
fn an_atom_buried_in_a_close_packed_cluster_is_dark() {
    // The centre of a face-centred cubic cluster of touching spheres, two shells deep.
    let (r, a) = (1.5f32, 1.5f32 * 2.0 * std::f32::consts::SQRT_2);
    let mut spheres = vec![Vec4::new(0.0, 0.0, 0.0, r)];
    for x in -2i32..=2 {
        for y in -2i32..=2 {
            for z in -2i32..=2 {
                for corner in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    let p = (Vec3::new(x as f32, y as f32, z as f32) + Vec3::from(corner)) * a;
                    if p != Vec3::ZERO && p.length() < 2.2 * a {
                        spheres.push(p.extend(r));
                    }
                }
            }
        }
    }
    let centre = ambient_occlusion(&spheres, 5.0)[0];
    for k in 0..16 {
        let n = lattice(k, 16).as_vec3();
        assert!(centre.at(n) < 0.2, "{centre:?} at {n}");
    }
}

#[test]
fn a_neighbour_shadows_the_side_that_faces_it() {
    let spheres = [Vec4::new(0.0, 0.0, 0.0, 1.5), Vec4::new(3.5, 0.0, 0.0, 1.5)];
    let o = ambient_occlusion(&spheres, 5.0)[0];
    assert!(o.at(Vec3::X) < 0.9 && o.at(-Vec3::X) > 0.99, "{o:?}");
    assert!(o.linear.x < 0.0 && o.linear.truncate().y.hypot(o.linear.z) < 0.02, "{o:?}");
}

#[test]
fn packing_keeps_no_occlusion_exact_and_the_rest_to_a_byte() {
    assert_eq!(Occlusion::NONE.pack_snorm8(), 0x0000_007f);
    let o = Occlusion { constant: 0.4, linear: Vec3::new(-0.3, 0.2, 0.05) };
    let bytes = o.pack_snorm8().to_le_bytes();
    let unpacked: Vec<f32> = bytes.iter().map(|&b| (b as i8) as f32 / 127.0).collect();
    for (got, want) in unpacked.iter().zip([0.4, -0.3, 0.2, 0.05]) {
        assert!((got - want).abs() <= 0.5 / 127.0, "{got} {want}");
    }
    let half = o.with_strength(0.5);
    assert!((half.constant - 0.7).abs() < 1e-6 && (half.linear - o.linear * 0.5).length() < 1e-6);
}

#[test]
fn settings_refuse_absurd_values() {
    let ok = OcclusionSettings::default();
    assert!(ok.validate().is_ok());
    assert!(OcclusionSettings { radius_angstrom: 1.0e6, ..ok }.validate().is_err());
    assert!(OcclusionSettings { radius_angstrom: f32::NAN, ..ok }.validate().is_err());
    assert!(OcclusionSettings { strength: 2.0, ..ok }.validate().is_err());
}

#[test]
fn a_heap_of_atoms_stays_within_the_bounds() {
    // 20,000 atoms in a 5 Å cube (a broken file): each near run of cells is taken up to its
    // bound and the far cells' sums grow past the depth that is black, so the values mean
    // little; they must still come, finite and packable.
    let mut seed = 7u64;
    let mut random = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32 * 5.0
    };
    let spheres: Vec<Vec4> = (0..20_000).map(|_| Vec4::new(random(), random(), random(), 1.7)).collect();
    let occlusion = ambient_occlusion(&spheres, 5.0);
    assert_eq!(occlusion.len(), spheres.len());
    for o in occlusion {
        assert!(o.constant.is_finite() && o.linear.is_finite(), "{o:?}");
    }
}

/// Spearman's rank correlation: Pearson's of the ranks.
fn spearman(pairs: &[(f64, f64)]) -> f64 {
    let rank = |v: Vec<f64>| {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut ranks = vec![0.0; v.len()];
        for (k, &i) in order.iter().enumerate() {
            ranks[i] = k as f64;
        }
        ranks
    };
    let ours = rank(pairs.iter().map(|p| p.0).collect());
    let truth = rank(pairs.iter().map(|p| p.1).collect());
    pearson(&ours.into_iter().zip(truth).collect::<Vec<_>>())
}

/// An atom's exposed surface points (normals) with their brute-force occlusion.
struct AtomTruth {
    atom: usize,
    points: Vec<(Vec3, f64)>,
}

/// The brute-force occlusion of about `atoms` atoms spread through `spheres` (every k-th): at
/// each of 24 lattice points of its surface that no other sphere buries, 256 rays.
fn truth(spheres: &[Vec4], radius: f32, atoms: usize) -> Vec<AtomTruth> {
    let step = (spheres.len() / atoms).max(1);
    (0..spheres.len())
        .step_by(step)
        .filter_map(|i| {
            let s = spheres[i];
            let (c, r) = (s.truncate().as_dvec3(), s.w as f64);
            let others: Vec<Vec4> = (0..spheres.len())
                .filter(|&j| j != i && spheres[j].truncate().distance(s.truncate()) < s.w + radius + spheres[j].w)
                .map(|j| spheres[j])
                .collect();
            let mut points = Vec::new();
            for k in 0..24 {
                let n = lattice(k, 24);
                let p = c + n * r;
                if !others.iter().any(|o| p.distance(o.truncate().as_dvec3()) < o.w as f64) {
                    points.push((n.as_vec3(), brute_force(&others, p, n, radius as f64, 256)));
                }
            }
            (!points.is_empty()).then_some(AtomTruth { atom: i, points })
        })
        .collect()
}

/// How ours compares with the truth: per atom (the means over its points) and per point.
struct Score {
    atom_pearson: f64,
    atom_spearman: f64,
    atom_error: f64,
    point_pearson: f64,
    point_error: f64,
}

fn score(truth: &[AtomTruth], ours: &[Occlusion]) -> Score {
    let (mut points, mut means) = (Vec::new(), Vec::new());
    for t in truth {
        let pairs: Vec<(f64, f64)> = t.points.iter().map(|(n, b)| (ours[t.atom].at(*n) as f64, *b)).collect();
        let len = pairs.len() as f64;
        means.push(pairs.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / len, b + p.1 / len)));
        points.extend(pairs);
    }
    let error = |p: &[(f64, f64)]| p.iter().map(|(a, b)| (a - b).abs()).sum::<f64>() / p.len() as f64;
    Score {
        atom_pearson: pearson(&means),
        atom_spearman: spearman(&means),
        atom_error: error(&means),
        point_pearson: pearson(&points),
        point_error: error(&points),
    }
}

/// The spheres of a test file's first model (Bondi radii).
fn spheres_of(file: &str) -> Vec<Vec4> {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let loaded = crate::structure::load_path(std::path::Path::new(&path)).unwrap();
    loaded.structure.atoms.iter().map(|a| a.position.extend(a.element.vdw_radius_angstrom())).collect()
}

#[test]
fn matches_brute_force_ray_casting() {
    // A peptide, HIV protease with its inhibitor and adenylate kinase: up to 600 atoms of each.
    for file in ["nmr_neopetrosiamide.pdb", "1hvr.pdb", "adk_open.pdb"] {
        let spheres = spheres_of(file);
        let truth = truth(&spheres, DEFAULT_RADIUS_ANGSTROM, 600);
        let s = score(&truth, &ambient_occlusion(&spheres, DEFAULT_RADIUS_ANGSTROM));
        println!(
            "{file}: {} atoms: per atom Pearson {:.3}, Spearman {:.3}, mean absolute error {:.3}; per point Pearson {:.3}, mean absolute error {:.3}",
            truth.len(),
            s.atom_pearson,
            s.atom_spearman,
            s.atom_error,
            s.point_pearson,
            s.point_error
        );
        // Measured over the three: 0.935-0.950, 0.896-0.940, 0.062-0.078; 0.894-0.912,
        // 0.101-0.118.
        assert!(s.atom_spearman >= 0.88, "{file}: per-atom Spearman {}", s.atom_spearman);
        assert!(s.atom_pearson >= 0.92, "{file}: per-atom Pearson {}", s.atom_pearson);
        assert!(s.point_pearson >= 0.88, "{file}: per-point Pearson {}", s.point_pearson);
        assert!(s.atom_error <= 0.085, "{file}: per-atom mean absolute error {}", s.atom_error);
        assert!(s.point_error <= 0.125, "{file}: per-point mean absolute error {}", s.point_error);
    }
}
