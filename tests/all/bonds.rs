//! Bonds on the real renderer: a lone cylinder against its analytic silhouette and depth, a
//! blurred bond's coverage against its area and the reference, lens-mask against the reference,
//! the styles on real files, and what the command line refuses.

use super::support::{
    atoms, data, fails_with, lens_mask_against_reference, linear, pixel_ray, pixel_size, render_linear, standard_view,
};
use bevy::math::{DVec3, Vec3};
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{Lens, LookAt, NEAR_PLANE_ANGSTROM};
use molfocus::pixels::quality::{psnr, ssim};
use molfocus::render::{DepthOfFieldSettings, DofMode, FrameCapture, Shading};
use molfocus::representation::style::{Representation, Style, StyleSizes};
use molfocus::scene::{ColorScheme, Molecule};
use molfocus::structure::Element;

const W: u32 = 240;
const H: u32 = 160;

fn look() -> LookAt {
    LookAt { eye: Vec3::new(0.0, 0.0, 60.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 30.0 }
}

/// Two carbons joined by a stated bond of `radius`, drawn as ball-and-stick with atoms far
/// thinner than the bond (so that the cylinder runs from centre to centre), flat white.
fn one_bond(a: Vec3, b: Vec3, radius: f32, dof: Option<DepthOfFieldSettings>, shading: Shading) -> FrameCapture {
    let mut r = HeadlessRenderer::new(W, H).unwrap();
    r.set_camera(&look()).unwrap();
    r.set_shading(shading);
    r.set_coloring(ColorScheme::Uniform([255; 3]));
    r.set_depth_of_field(dof).unwrap();
    let sizes = StyleSizes { atom_scale: 0.01, bond_radius: Some(radius), ..Default::default() };
    r.set_style(Representation { base: Style::BallAndStick, sizes, ..Default::default() });
    let mut loaded = atoms(&[(Element::C, a), (Element::C, b)]);
    loaded.structure.bonds = vec![[0, 1]];
    r.set_molecule(Molecule::new("bond", loaded));
    r.render().unwrap()
}

/// The ray's entry into the cylinder of `radius` around a-b (f64, from the quadratic in the
/// ray parameter of the ray's part across the axis): entry distance, the miss margin (the
/// lines' distance less the radius) and the axial fraction at the entry.
fn ray_cylinder(o: DVec3, d: DVec3, a: DVec3, b: DVec3, radius: f64) -> (Option<f64>, f64, f64) {
    let axis = (b - a).normalize();
    let (oa, d_across) = (o - a, d - axis * d.dot(axis));
    let o_across = oa - axis * oa.dot(axis);
    let (qa, qb, qc) = (d_across.length_squared(), o_across.dot(d_across), o_across.length_squared() - radius * radius);
    let normal = d.cross(axis).normalize();
    let margin = oa.dot(normal).abs() - radius;
    let disc = qb * qb - qa * qc;
    if disc < 0.0 {
        return (None, margin, f64::NAN);
    }
    let t = (-qb - disc.sqrt()) / qa;
    let along = (o + d * t - a).dot(axis) / (b - a).length();
    ((0.0..=1.0).contains(&along).then_some(t), margin, along)
}

#[test]
fn a_lone_bond_covers_its_analytic_silhouette_at_its_depth() {
    // Tilted in depth and across the view, off centre: perspective and foreshortening.
    let (a, b, radius) = (Vec3::new(-9.0, -4.0, -3.0), Vec3::new(6.0, 5.0, 6.0), 1.2f32);
    let frame = one_bond(a, b, radius, None, Shading::Flat);
    let view = look().view_from_world().as_dmat4();
    let (mut predicted, mut rendered, mut far_misses, mut checked, mut worst_depth) = (0, 0, 0, 0, 0.0f64);
    let size = bevy::math::Vec2::new(W as f32, H as f32);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size, x, y);
            let (hit, margin, along) = ray_cylinder(o, d, a.as_dvec3(), b.as_dvec3(), radius as f64);
            let lit = frame.pixel(x, y)[..3] != [0, 0, 0];
            predicted += hit.is_some() as u32;
            rendered += lit as u32;
            let px = pixel_size(&look(), H, 60.0);
            // Within a pixel of the sides or of an end the pixel may go either way (the ends
            // are the tiny atoms' to close).
            let near_end = (along.min(1.0 - along) * (b - a).length() as f64).abs() < 2.0 * px;
            if hit.is_some() != lit && margin.abs() > px && !near_end {
                far_misses += 1;
            }
            if let Some(t) = hit.filter(|_| margin < -0.1 && !near_end) {
                let view_z = -view.transform_point3(o + d * t).z;
                let expected = NEAR_PLANE_ANGSTROM as f64 / view_z;
                worst_depth = worst_depth.max((frame.depth_at(x, y) as f64 - expected).abs() / expected);
                checked += 1;
            }
        }
    }
    assert_eq!(far_misses, 0, "pixels wrong by more than a pixel from the silhouette");
    let area_error = (rendered as f64 - predicted as f64).abs() / predicted as f64;
    assert!(predicted > 800 && area_error < 0.02, "predicted {predicted}, rendered {rendered}");
    assert!(checked > 600 && worst_depth < 1e-4, "{checked} pixels, worst relative depth error {worst_depth}");
}

/// A bond across the view at 60 Å, blurred by a circle of confusion of 1.5 Å (focus at 40 Å).
const BLUR: Lens = Lens { focus_distance: 40.0, aperture_radius: 3.0 };

fn across(radius: f32, dof: Option<DepthOfFieldSettings>, shading: Shading) -> FrameCapture {
    one_bond(Vec3::new(-6.0, 0.5, 0.0), Vec3::new(6.0, -0.5, 0.0), radius, dof, shading)
}

#[test]
fn a_blurred_bond_keeps_its_area_and_matches_the_reference() {
    let (radius, length) = (0.5f32, (12.0f32 * 12.0 + 1.0).sqrt());
    assert!((BLUR.coc_radius(60.0) - 1.5).abs() < 1e-5);
    let coverage = linear(&across(radius, Some(DepthOfFieldSettings::new(DofMode::Coverage, BLUR, 1)), Shading::Flat));
    let px = pixel_size(&look(), H, 60.0) as f32;
    let covered: f32 = coverage.rgb.iter().map(|p| p[0]).sum::<f32>() * px * px;
    let area = 2.0 * radius * length;
    assert!((covered / area - 1.0).abs() < 0.03, "blur moved coverage: {covered} vs {area}");
    let peak = coverage.rgb.iter().map(|p| p[0]).fold(0.0, f32::max);
    assert!(peak < 0.6, "a bond thinner than its blur is translucent everywhere: {peak}");
    let reference =
        linear(&across(radius, Some(DepthOfFieldSettings::new(DofMode::Reference, BLUR, 256)), Shading::Flat));
    let worst = coverage.rgb.iter().zip(&reference.rgb).map(|(a, b)| (a[0] - b[0]).abs()).fold(0.0, f32::max);
    assert!(worst < 0.04, "the bond's coverage against the 256-sample reference: {worst}");
}

#[test]
fn a_bond_in_focus_renders_exactly_as_the_sharp_pass() {
    for shading in [Shading::Flat, Shading::Lit] {
        let sharp = across(0.5, None, shading);
        let in_focus = Lens { focus_distance: 60.0, aperture_radius: 3.0 };
        let coverage = across(0.5, Some(DepthOfFieldSettings::new(DofMode::Coverage, in_focus, 1)), shading);
        assert!(sharp.rgba == coverage.rgba, "{shading:?}");
        assert_eq!(sharp.depth, coverage.depth);
        assert!(sharp.rgba.chunks(4).filter(|p| p[0] > 0).count() > 200);
    }
}

/// Bonds are perceived once per structure and drawn from their atoms' positions: moving the
/// atoms (as a trajectory frame does) moves the sticks, even apart past bonding distance, and
/// the picture is the one a file stating that bond at the new positions gives.
#[test]
fn sticks_follow_their_atoms_through_a_trajectory() {
    let licorice = || Representation { base: Style::Licorice, ..Default::default() };
    let renderer = || {
        let mut r = HeadlessRenderer::new(W, H).unwrap();
        r.set_camera(&look()).unwrap();
        r.set_shading(Shading::Flat);
        r.set_coloring(ColorScheme::Uniform([255; 3]));
        r.set_style(licorice());
        r
    };
    // Two carbons 1.5 Å apart: bonded by distance.
    let mut moving = renderer();
    moving.set_molecule(Molecule::new("pair", atoms(&[(Element::C, Vec3::ZERO), (Element::C, Vec3::X * 1.5)])));
    moving.render().unwrap();
    let (a, b) = (Vec3::new(-4.0, 1.0, 0.0), Vec3::new(4.0, 1.0, 0.0));
    moving.set_atom_positions(&[a, b]).unwrap();
    let moved = moving.render().unwrap();
    let mut stated = atoms(&[(Element::C, a), (Element::C, b)]);
    stated.structure.bonds = vec![[0, 1]];
    let mut fresh = renderer();
    fresh.set_molecule(Molecule::new("stated", stated));
    let expected = fresh.render().unwrap();
    assert!(moved.rgba == expected.rgba, "the moved stick is drawn where a stated bond at the new positions is");
    let middle = look().project_to_pixel((a + b) * 0.5, bevy::math::Vec2::new(W as f32, H as f32)).unwrap();
    assert_ne!(moved.pixel(middle.x as u32, middle.y as u32)[..3], [0, 0, 0], "8 Å apart, still joined");
}

#[test]
fn licorice_coverage_of_adenylate_kinase_is_close_to_the_reference() {
    for style in [Style::Licorice, Style::BallAndStick] {
        let mut r = standard_view(320, 180);
        r.set_shading(Shading::Flat);
        r.set_style(Representation { base: style, ..Default::default() });
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        let reference = render_linear(&mut r, DofMode::Reference, lens, 128);
        let coverage = render_linear(&mut r, DofMode::Coverage, lens, 1);
        let sharp = render_linear(&mut r, DofMode::Off, lens, 1);
        let (s, p) = (ssim(&coverage, &reference, None), psnr(&coverage, &reference, None));
        let s_sharp = ssim(&sharp, &reference, None);
        eprintln!("{style:?}: coverage SSIM {s} PSNR {p}, sharp {s_sharp}");
        assert!(s > 0.9 && p > 26.0 && s > s_sharp + 0.05, "{style:?}: coverage SSIM {s}, PSNR {p}, sharp {s_sharp}");
    }
}

#[test]
fn bonds_follow_the_files_and_the_rules() {
    // adk_oplsaa.pdb: 11,084 four-site waters (OW, HW1, HW2 and the massless MW) bond O-H
    // twice each and nothing else; the four Na+ ions bond nothing.
    let loaded = molfocus::structure::load_path(&data("adk_oplsaa.pdb")).unwrap();
    let s = &loaded.structure;
    let bonds = molfocus::representation::bonds::perceive(s);
    let mut per_atom = vec![0u32; s.atoms.len()];
    for &[a, b] in &bonds.pairs {
        per_atom[a as usize] += 1;
        per_atom[b as usize] += 1;
        let d = s.atoms[a as usize].position.distance(s.atoms[b as usize].position);
        let reach = s.atoms[a as usize].element.covalent_radius_angstrom()
            + s.atoms[b as usize].element.covalent_radius_angstrom()
            + molfocus::representation::bonds::BOND_TOLERANCE_ANGSTROM;
        assert!(d > 0.4 && d < reach, "{d}");
    }
    let mut waters = 0;
    for residue in s.residues.iter().filter(|r| r.name.as_str() == "SOL") {
        waters += 1;
        let counts: Vec<(String, u32)> = (residue.atoms.start..residue.atoms.end)
            .map(|i| (s.atoms[i as usize].name.as_str().to_string(), per_atom[i as usize]))
            .collect();
        assert_eq!(counts, [("OW".into(), 2), ("HW1".into(), 1), ("HW2".into(), 1), ("MW".into(), 0)], "{residue:?}");
    }
    assert_eq!(waters, 11_084);
    for residue in s.residues.iter().filter(|r| r.name.as_str() == "NA+") {
        assert_eq!(per_atom[residue.atoms.start as usize], 0, "an ion bonds nothing");
    }
    // The protein (adk_open.pdb, with its hydrogens): no atom has more than four bonds.
    let adk = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap().structure;
    let bonds = molfocus::representation::bonds::perceive(&adk);
    let mut per_atom = vec![0u32; adk.atoms.len()];
    for &[a, b] in &bonds.pairs {
        per_atom[a as usize] += 1;
        per_atom[b as usize] += 1;
    }
    let lone = per_atom.iter().filter(|&&n| n == 0).count();
    assert!(per_atom.iter().all(|&n| n <= 4), "at most four bonds an atom");
    assert!(lone <= 2, "{lone} atoms without a bond (a terminal oxygen can stand apart)");
    assert!(
        bonds.pairs.len() > adk.atoms.len() && bonds.pairs.len() < adk.atoms.len() * 11 / 10,
        "{}",
        bonds.pairs.len()
    );
}

/// Lens-mask tests each lens sample's ray against each bond's cylinder as the sharp pass tests
/// the pinhole ray, so with bonds it still equals the reference with the same samples.
#[test]
fn lens_mask_with_bonds_equals_the_reference_with_the_same_samples() {
    let mut r = standard_view(320, 180);
    for (style, aperture, shading) in [
        (Style::Licorice, 10.0, Shading::Flat),
        (Style::BallAndStick, 10.0, Shading::Lit),
        (Style::Licorice, 30.0, Shading::Lit),
    ] {
        r.set_style(Representation { base: style, ..Default::default() });
        r.set_shading(shading);
        let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
        let (mask, differences, mean) = lens_mask_against_reference(&mut r, lens, 64);
        let case = format!("{style:?}, aperture {aperture}, {shading:?}");
        eprintln!("{case}: lens-mask-64 against reference-64, mean absolute difference {mean:.3} of 255");
        // As for atoms alone: under a quarter of an 8-bit step on average.
        assert!(mean < 0.25, "{case}: mean absolute difference {mean} of 255");
        let off = differences.chunks(4).filter(|px| px[..3].iter().any(|&d| d > 12.0)).count();
        assert!(off <= 3, "{case}: {off} pixels differ by more than 12 of 255");
        let stats = mask.lens_mask.expect("a lens-mask frame counts its fragments");
        assert_eq!((stats.degraded_pixels, stats.lost_fragments), (0, 0), "{case}: {stats:?}");
    }
}

#[test]
fn the_command_line_names_bad_styles() {
    let pdb = data("adk_open.pdb");
    let pdb = pdb.to_str().unwrap();
    let out = std::env::temp_dir().join("molfocus-bonds-cli.png");
    let out = out.to_str().unwrap();
    fails_with(
        &["render", pdb, "-o", out, "--style", "ribbons"],
        &["--style", "spheres, ball-and-stick, licorice, cartoon, surface or hidden"],
    );
    fails_with(&["render", pdb, "-o", out, "--style", "licorice:resname XYZ"], &["--style", "XYZ"]);
    fails_with(&["render", pdb, "-o", out, "--style", "licorice", "--bond-radius", "0"], &["--bond-radius"]);
}
