use super::*;
use glam::DVec3;
use wide::f32x8;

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

fn peptide() -> Vec<Vec4> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/nmr_neopetrosiamide.pdb");
    let loaded = crate::structure::load_path(std::path::Path::new(path)).unwrap();
    loaded.structure.atoms.iter().map(|a| a.position.extend(a.element.vdw_radius_angstrom())).collect()
}

#[test]
fn matches_brute_force_ray_casting_on_a_peptide() {
    let spheres = peptide();
    let radius = DEFAULT_RADIUS_ANGSTROM;
    let ours = ambient_occlusion(&spheres, radius);
    // Surface points of every atom that no other sphere buries (a hidden point shades nothing).
    let (mut points, mut means) = (Vec::new(), Vec::new());
    for (i, s) in spheres.iter().enumerate() {
        let (c, r) = (s.truncate().as_dvec3(), s.w as f64);
        let others: Vec<Vec4> = (0..spheres.len())
            .filter(|&j| j != i && spheres[j].truncate().distance(s.truncate()) < s.w + radius + spheres[j].w)
            .map(|j| spheres[j])
            .collect();
        let mut atom = Vec::new();
        for k in 0..24 {
            let n = lattice(k, 24);
            let p = c + n * r;
            let buried = others.iter().any(|o| p.distance(o.truncate().as_dvec3()) < o.w as f64);
            if !buried {
                atom.push((ours[i].at(n.as_vec3()) as f64, brute_force(&others, p, n, radius as f64, 256)));
            }
        }
        if !atom.is_empty() {
            let len = atom.len() as f64;
            means.push(atom.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / len, b + p.1 / len)));
        }
        points.extend(atom);
    }
    let mean_error = |pairs: &[(f64, f64)]| pairs.iter().map(|(a, b)| (a - b).abs()).sum::<f64>() / pairs.len() as f64;
    let (mae, atom_mae) = (mean_error(&points), mean_error(&means));
    let (per_point, per_atom) = (pearson(&points), pearson(&means));
    println!(
        "{} atoms, {} points: Pearson {per_point:.3} per point, {per_atom:.3} per atom; mean absolute error {mae:.3} per point, {atom_mae:.3} per atom",
        spheres.len(),
        points.len()
    );
    // Measured 0.948, 0.986, 0.085 and 0.041 (at the 16 points of a fixed lattice, before the
    // exposed points were picked from 96: 0.88, 0.87 and 0.11 per point). The best function
    // linear in n fitted to the brute force itself (48 points an atom) has a mean error of
    // 0.06-0.07 per point here: no 4-number linear representation reaches 0.05 per point on
    // this peptide (docs/method.md "Ambient occlusion").
    assert!(per_atom >= 0.95, "per-atom Pearson {per_atom}");
    assert!(per_point >= 0.93, "per-point Pearson {per_point}");
    assert!(atom_mae <= 0.05, "per-atom mean absolute error {atom_mae}");
    assert!(mae <= 0.095, "per-point mean absolute error {mae}");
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
fn the_blocked_cap_is_the_tangent_cone_when_the_tangent_point_is_in_reach() {
    let sine = |offset: Vec3, r_j: f32, reach: f32| {
        blocked_sines(caps::splat_lanes(offset), f32x8::splat(r_j), reach).to_array()[0]
    };
    // d = 5, r_j = 3: tangent at t = 4, sin = 3/5.
    assert!((sine(Vec3::new(0.0, 3.0, 4.0), 3.0, 10.0) - 0.6).abs() < 1e-6);
    // The tangent out of reach: the ray ends at t = 2, cos = (4 + 25 - 9) / 20 = 1: nothing.
    assert!(sine(Vec3::new(5.0, 0.0, 0.0), 3.0, 2.0).abs() < 1e-3);
    // Ends at t = 3: cos = (9 + 25 - 9) / 30 = 5/6.
    let clipped = (1.0f32 - 25.0 / 36.0).sqrt();
    assert!((sine(Vec3::new(0.0, 0.0, -5.0), 3.0, 3.0) - clipped).abs() < 1e-6);
    // A neighbour holding the point blocks at least its hemisphere.
    assert!(sine(Vec3::new(1.0, 0.0, 0.0), 2.0, 5.0) > 1.0);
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
    // 20,000 atoms in a 5 Å cube (a broken file): every list of neighbours stops at its bound
    // (inside the grid's runs, which hold thousands here), past which the heap is seen in
    // part, so its values mean little; they must still come, finite and packable.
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
