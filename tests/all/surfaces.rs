//! Molecular surfaces on the real renderer: the sharp frame's silhouette and depth against an
//! independent solvent-excluded surface in f64 (a probe point lies outside the surface where a
//! probe centre, a point outside every accessible sphere, is within the probe's radius of it:
//! the accessible spheres' exposed surface sampled densely and searched, no grid), on HIV
//! protease's inhibitor pocket; every depth-of-field mode against the reference; picking; bad
//! input.

use super::support::{data, fails_with, lens_mask_against_reference, pixel_ray, ray_sphere, render_linear};
use bevy::math::{DVec3, Vec3};
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{Lens, LookAt};
use molfocus::pixels::quality::{psnr, ssim};
use molfocus::render::DofMode;
use molfocus::representation::style::Representation;
use molfocus::scene::Molecule;
use molfocus::selection::Selection;
use std::collections::HashMap;

const PROBE: f64 = 1.4;

/// The solvent-excluded surface of spheres (centre, van der Waals radius), f64.
struct Truth {
    /// The accessible spheres, radius r + p, in cells of `cell` Å.
    spheres: HashMap<[i32; 3], Vec<(DVec3, f64)>>,
    /// The accessible spheres' exposed surface, sampled, in cells of `cell` Å.
    exposed: HashMap<[i32; 3], Vec<DVec3>>,
    all: Vec<(DVec3, f64)>,
}

const CELL: f64 = 3.2;

fn cell_of(p: DVec3) -> [i32; 3] {
    (p / CELL).floor().as_ivec3().to_array()
}

fn around(c: [i32; 3]) -> impl Iterator<Item = [i32; 3]> {
    (0..27).map(move |k| [c[0] + k % 3 - 1, c[1] + (k / 3) % 3 - 1, c[2] + k / 9 - 1])
}

impl Truth {
    /// `spacing`: the exposed surface's samples lie about that far apart, Å.
    fn new(atoms: &[(DVec3, f64)], spacing: f64) -> Truth {
        let all: Vec<(DVec3, f64)> = atoms.iter().map(|&(c, r)| (c, r + PROBE)).collect();
        let mut spheres: HashMap<[i32; 3], Vec<(DVec3, f64)>> = HashMap::new();
        for &s in &all {
            spheres.entry(cell_of(s.0)).or_default().push(s);
        }
        let mut exposed: HashMap<[i32; 3], Vec<DVec3>> = HashMap::new();
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        for &(c, r) in &all {
            let n = (4.0 * std::f64::consts::PI * r * r / (spacing * spacing)).ceil() as usize;
            let near: Vec<(DVec3, f64)> = around(cell_of(c))
                .flat_map(|k| spheres.get(&k).into_iter().flatten().copied())
                .filter(|&(d, s)| d != c && d.distance(c) < r + s)
                .collect();
            for i in 0..n {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let ring = (1.0 - z * z).sqrt();
                let p = c + r * DVec3::new(ring * (golden * i as f64).cos(), ring * (golden * i as f64).sin(), z);
                if near.iter().all(|&(d, s)| p.distance_squared(d) >= s * s) {
                    exposed.entry(cell_of(p)).or_default().push(p);
                }
            }
        }
        Truth { spheres, exposed, all }
    }

    /// The signed distance to the surface where it is within the probe's radius of x (the
    /// probe's reach p - d, d the distance to the exposed accessible surface), outside the
    /// accessible spheres p or more.
    fn field(&self, x: DVec3) -> f64 {
        let c = cell_of(x);
        let in_accessible = around(c)
            .flat_map(|k| self.spheres.get(&k).into_iter().flatten())
            .any(|&(d, s)| x.distance_squared(d) < s * s);
        if !in_accessible {
            return PROBE;
        }
        let nearest = around(c)
            .flat_map(|k| self.exposed.get(&k).into_iter().flatten())
            .map(|p| p.distance_squared(x))
            .fold(f64::INFINITY, f64::min)
            .sqrt();
        PROBE - nearest
    }

    /// Where the ray first enters the surface: from its entry into the accessible spheres'
    /// union, by sphere tracing of the field (Lipschitz 1) and bisection.
    fn first_hit(&self, origin: DVec3, dir: DVec3) -> Option<f64> {
        let enter = self.all.iter().filter_map(|&(c, r)| ray_sphere(origin, dir, c, r).0).fold(f64::INFINITY, f64::min);
        if !enter.is_finite() {
            return None;
        }
        let (mut before, mut t) = (enter, enter);
        for _ in 0..2000 {
            let f = self.field(origin + dir * t);
            if f < 0.0 {
                // Bisect between the last outside point and here.
                let (mut lo, mut hi) = (before, t);
                for _ in 0..20 {
                    let m = 0.5 * (lo + hi);
                    if self.field(origin + dir * m) < 0.0 { hi = m } else { lo = m }
                }
                return Some(0.5 * (lo + hi));
            }
            before = t;
            t += f.max(0.01);
            if t > enter + 80.0 {
                return None;
            }
        }
        None
    }
}

/// HIV protease (1HVR) and its inhibitor XK2.
fn protease() -> (Molecule, Vec<(DVec3, f64)>, Vec3) {
    let loaded = molfocus::structure::load_path(&data("1hvr.pdb")).unwrap();
    let structure = &loaded.structure;
    let protein = "protein".parse::<Selection>().unwrap().atoms(structure).unwrap();
    let atoms = protein
        .indices()
        .map(|i| {
            let a = &structure.atoms[i as usize];
            (a.position.as_dvec3(), a.element.vdw_radius_angstrom() as f64)
        })
        .collect();
    let ligand = "resname XK2".parse::<Selection>().unwrap().atoms(structure).unwrap();
    let centre = ligand.indices().map(|i| structure.atoms[i as usize].position).sum::<Vec3>() / ligand.len() as f32;
    (Molecule::new("1hvr", loaded), atoms, centre)
}

fn surface_style(rules: &[&str]) -> Representation {
    let mut representation = Representation::default();
    for text in ["hidden", "surface:protein"].iter().chain(rules) {
        representation.add(text).unwrap();
    }
    representation
}

/// Into the pocket, over the flaps.
fn pocket_view(centre: Vec3) -> LookAt {
    LookAt { eye: centre + Vec3::new(0.0, 38.0, 14.0), target: centre, up: Vec3::Z, fov_y_degrees: 35.0 }
}

/// The sharp frame's silhouette and view depth of `molecule` wrapped whole (`atoms`: its
/// spheres) against the independent surface: IoU ≥ 0.98, median depth error ≤ 0.25 Å over the
/// pixels both cover.
fn assert_shape(name: &str, molecule: Molecule, atoms: &[(DVec3, f64)], look: LookAt) {
    let (width, height) = (160, 120);
    let mut r = HeadlessRenderer::new(width, height).unwrap();
    r.set_camera(&look).unwrap();
    r.set_style(surface_style(&[]));
    r.set_molecule(molecule);
    let depth = r.render_view_depth().unwrap();
    let truth = Truth::new(atoms, 0.2);
    let forward = (look.target - look.eye).normalize().as_dvec3();
    let pixels: Vec<(u32, u32)> = (0..height).flat_map(|y| (0..width).map(move |x| (x, y))).collect();
    let expected: Vec<Option<f64>> = std::thread::scope(|scope| {
        let chunks: Vec<_> = pixels
            .chunks(pixels.len().div_ceil(4))
            .map(|chunk| {
                let truth = &truth;
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|&(x, y)| {
                            let (origin, dir) =
                                pixel_ray(&look, bevy::math::Vec2::new(width as f32, height as f32), x, y);
                            truth.first_hit(origin, dir).map(|t| t * dir.dot(forward))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        chunks.into_iter().flat_map(|c| c.join().unwrap()).collect()
    });
    let drawn: Vec<bool> = depth.iter().map(|d| !d.is_nan()).collect();
    let want: Vec<bool> = expected.iter().map(Option::is_some).collect();
    let iou = super::support::iou(&drawn, &want);
    let mut errors: Vec<f64> = depth
        .iter()
        .zip(&expected)
        .filter_map(|(d, e)| Some((*d as f64 - (*e)?).abs()).filter(|_| !d.is_nan()))
        .collect();
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let covered = want.iter().filter(|&&w| w).count();
    assert!(covered > pixels.len() / 4, "{name}: the surface fills the view: {covered}");
    assert!(iou >= 0.98, "{name}: silhouette IoU {iou}");
    let tail = errors[errors.len() * 9 / 10];
    assert!(median <= 0.25, "{name}: median depth error {median} Å (90th percentile {tail})");
    println!("{name} surface shape: IoU {iou:.4}, median depth error {median:.3} Å");
}

/// On HIV protease, into its inhibitor's pocket.
#[test]
fn the_drawn_surface_is_the_solvent_excluded_surface() {
    let (molecule, atoms, centre) = protease();
    assert_shape("1hvr", molecule, &atoms, pocket_view(centre));
}

/// On a frame of adenylate kinase's trajectory (adk_dims.dcd), whose grid is built from the
/// frame's positions.
#[test]
fn the_surface_of_a_trajectory_frame_is_its_solvent_excluded_surface() {
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let mut frames = molfocus::trajectory::open(&data("adk_dims.dcd"), loaded.structure.atoms.len()).unwrap();
    let mut positions = Vec::new();
    frames.source.read_frame(60, &mut positions).unwrap();
    let atoms: Vec<(DVec3, f64)> = positions
        .iter()
        .zip(&loaded.structure.atoms)
        .map(|(p, a)| (p.as_dvec3(), a.element.vdw_radius_angstrom() as f64))
        .collect();
    let centre = positions.iter().sum::<Vec3>() / positions.len() as f32;
    let look = LookAt { eye: centre + Vec3::new(0.0, 0.0, 90.0), target: centre, up: Vec3::Y, fov_y_degrees: 40.0 };
    assert_shape("adk_dims frame 60", Molecule::new("adk", loaded).with_positions(&positions), &atoms, look);
}

/// The pocket figure's depth of field: the inhibitor in focus, the protease's surface around
/// it blurred. Lens-mask with 64 samples equals the 64-sample reference (within 0.2 dB against
/// the 256-sample reference), coverage is close to the 256-sample reference.
#[test]
fn every_mode_blurs_the_surface_as_the_reference_does() {
    let (molecule, _, centre) = protease();
    let mut r = HeadlessRenderer::new(160, 120).unwrap();
    let look = LookAt { eye: centre + Vec3::new(0.0, 60.0, 22.0), ..pocket_view(centre) };
    r.set_camera(&look).unwrap();
    r.set_style(surface_style(&["ball-and-stick:resname XK2"]));
    r.set_molecule(molecule);
    let lens = Lens { focus_distance: (look.target - look.eye).length(), aperture_radius: 6.0 };
    let reference = render_linear(&mut r, DofMode::Reference, lens, 256);
    let coverage = render_linear(&mut r, DofMode::Coverage, lens, 64);
    let reference_64 = render_linear(&mut r, DofMode::Reference, lens, 64);
    let lens_mask = render_linear(&mut r, DofMode::LensMask, lens, 64);
    let (p_mask, p_64) = (psnr(&lens_mask, &reference, None), psnr(&reference_64, &reference, None));
    let s = ssim(&coverage, &reference, None);
    println!("surface depth of field: coverage SSIM {s:.4}, lens-mask {p_mask:.2} dB, reference-64 {p_64:.2} dB");
    assert!((p_mask - p_64).abs() <= 0.2, "lens-mask {p_mask} dB, reference-64 {p_64} dB");
    let (_, _, mean) = lens_mask_against_reference(&mut r, lens, 64);
    assert!(mean < 0.5, "lens-mask differs from the reference by {mean} a byte");
    assert!(s >= 0.95, "coverage SSIM {s}");
}

/// A probe or a resolution out of range is an error naming its option.
#[test]
fn bad_surface_options_name_themselves() {
    let pdb = data("1hvr.pdb");
    let pdb = pdb.to_str().unwrap();
    let out = std::env::temp_dir().join("molfocus-bad-surface.png");
    let out = out.to_str().unwrap();
    let args = |extra: &'static [&'static str]| {
        let mut args = vec!["render", pdb, "-o", out, "--style", "surface:protein"];
        args.extend(extra);
        args
    };
    fails_with(&args(&["--probe", "-1"]), &["--probe", "-1", "[0, 10]"]);
    fails_with(&args(&["--probe", "nan"]), &["--probe"]);
    fails_with(&args(&["--surface-resolution", "0.01"]), &["--surface-resolution", "0.01", "[0.1, 5]"]);
}

/// During a trajectory the surface follows each frame: a frame's positions draw the surface a
/// fresh renderer draws of the structure with its atoms there.
#[test]
fn the_surface_follows_each_frame() {
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let mut frames = molfocus::trajectory::open(&data("adk_dims.dcd"), loaded.structure.atoms.len()).unwrap();
    let mut positions = Vec::new();
    frames.source.read_frame(90, &mut positions).unwrap();
    let molecule = Molecule::new("adk", loaded);
    let view = |molecule: Molecule| {
        let mut r = super::support::standard_view(96, 72);
        r.set_style(surface_style(&[]));
        r.set_molecule(molecule);
        r
    };
    let mut r = view(molecule.clone());
    let first = r.render().unwrap();
    r.set_atom_positions(&positions).unwrap();
    let moved = r.render().unwrap();
    assert!(moved.rgba != first.rgba, "frame 90 differs from the structure");
    assert!(moved.rgba == view(molecule.with_positions(&positions)).render().unwrap().rgba);
}

/// The window builds surfaces on a worker thread: the frames go on meanwhile (a trajectory
/// frame's surface follows when built), and the surface, once there, is the one built in the
/// frame.
#[test]
fn surfaces_from_the_worker_thread_are_the_immediate_ones() {
    let view = || {
        let mut r = super::support::standard_view(96, 72);
        r.set_style(surface_style(&[]));
        r
    };
    let immediate = view().render().unwrap();
    let mut r = view();
    r.world_mut().insert_resource(molfocus::scene::WorkTiming::Background);
    let arrived = (0..300).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(10));
        r.render().unwrap().rgba == immediate.rgba
    });
    assert!(arrived, "the worker's surface reached the screen");
}

/// A surface shadows what lies near it: the inhibitor in the protease's pocket is darker by
/// ambient occlusion with the protein as its surface than with the protein hidden, as with the
/// protein as spheres.
#[test]
fn a_surface_shadows_the_ligand_in_its_pocket() {
    let occlusion = |protein: &str| {
        let (molecule, _, _) = protease();
        let ligand: Vec<u32> =
            "resname XK2".parse::<Selection>().unwrap().atoms(&molecule.structure).unwrap().indices().collect();
        let mut r = HeadlessRenderer::new(32, 24).unwrap();
        let mut style = Representation::default();
        for text in [protein, "ball-and-stick:resname XK2"] {
            style.add(text).unwrap();
        }
        r.set_style(style);
        r.set_ambient_occlusion(molfocus::occlusion::OcclusionSettings {
            enabled: true,
            radius_angstrom: 5.0,
            strength: 1.0,
        });
        r.set_molecule(molecule);
        r.render().unwrap();
        let world = r.world_mut();
        let entities = world.resource::<molfocus::scene::MoleculeEntities>().atoms.clone();
        // The mean of the constant term, the first signed byte.
        let total: f64 = ligand
            .iter()
            .map(|&a| {
                let packed = world.get::<molfocus::scene::AtomOcclusion>(entities[a as usize]).unwrap().0;
                (packed as u8 as i8) as f64 / 127.0
            })
            .sum();
        total / ligand.len() as f64
    };
    let (hidden, surface, spheres) = (occlusion("hidden"), occlusion("surface"), occlusion("spheres"));
    assert!(surface < hidden - 0.1, "with the surface {surface}, without {hidden}");
    assert!((surface - spheres).abs() < 1e-9, "the surface's atoms shadow as their spheres: {surface} {spheres}");
}
