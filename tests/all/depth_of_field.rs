//! Depth of field on the real renderer: the coverage mode against the analytic coverage
//! function and against the accumulation reference; Bevy's baseline against our lens.

use super::support::{atoms, lens_mask_against_reference, linear, render_linear, standard_view};
use bevy::math::Vec3;
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{Lens, LookAt, lens_coverage};
use molfocus::pixels::quality::{psnr, ssim};
use molfocus::render::{DepthOfFieldSettings, DofMode, FrameCapture, Shading};
use molfocus::scene::{ColorScheme, Molecule};
use molfocus::structure::Element;

const SIZE: u32 = 200;

/// One flat white carbon at the origin, seen from +z at 100 Å through a 20-degree lens.
fn single_atom(mode: DofMode, lens: Lens, samples: u32) -> FrameCapture {
    single_atom_shaded(mode, lens, samples, Shading::Flat)
}

fn single_atom_shaded(mode: DofMode, lens: Lens, samples: u32, shading: Shading) -> FrameCapture {
    let mut r = HeadlessRenderer::new(SIZE, SIZE).unwrap();
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 100.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 20.0 };
    r.set_camera(&look).unwrap();
    r.set_shading(shading);
    r.set_coloring(ColorScheme::Uniform([255; 3]));
    let settings = DepthOfFieldSettings::new(mode, lens, samples);
    r.set_depth_of_field((mode != DofMode::Off).then_some(settings)).unwrap();
    r.set_molecule(Molecule::new("one", atoms(&[(Element::C, Vec3::ZERO)])));
    r.render().unwrap()
}

/// Å per pixel in the atom's plane (depth 100 Å, 20 degrees, 200 px).
fn pixel_size() -> f32 {
    2.0 * 100.0 * 10f32.to_radians().tan() / SIZE as f32
}

const OUT_OF_FOCUS: Lens = Lens { focus_distance: 80.0, aperture_radius: 8.0 };

#[test]
fn a_blurred_atom_follows_the_coverage_function_and_keeps_its_area() {
    let frame = single_atom(DofMode::Coverage, OUT_OF_FOCUS, 1);
    let image = linear(&frame);
    let (r, c) = (1.7, OUT_OF_FOCUS.coc_radius(100.0));
    assert!((c - 2.0).abs() < 1e-5);
    let centre = SIZE / 2;
    let mut worst = 0.0f32;
    for x in centre..SIZE {
        // The pinhole ray of pixel x passes the centre at this distance (closest approach).
        let d = (x as f32 + 0.5 - centre as f32) * pixel_size() * (100.0f32 / 100.0);
        let got = image.rgb[(centre * SIZE + x) as usize][0];
        worst = worst.max((got - lens_coverage(d, r, c)).abs());
    }
    assert!(worst < 0.02, "profile off by {worst}");
    let covered: f32 = image.rgb.iter().map(|p| p[0]).sum::<f32>() * pixel_size().powi(2);
    let area = std::f32::consts::PI * r * r;
    assert!((covered / area - 1.0).abs() < 0.02, "blur moved coverage: {covered} vs {area}");
}

#[test]
fn an_atom_in_focus_renders_exactly_as_the_sharp_pass() {
    for shading in [Shading::Flat, Shading::Lit] {
        let sharp = single_atom_shaded(DofMode::Off, OUT_OF_FOCUS, 1, shading);
        let in_focus = Lens { focus_distance: 100.0, aperture_radius: 8.0 };
        let coverage = single_atom_shaded(DofMode::Coverage, in_focus, 1, shading);
        assert!(sharp.rgba == coverage.rgba, "{shading:?}: the lens-averaged shading is the sharp one in focus");
        assert_eq!(sharp.depth, coverage.depth);
    }
}

/// Lit shells shade from the lens-averaged normal (one table lookup a fragment): the blurred
/// atom's image is the 1024-sample reference's, highlight and terminator included, for a
/// circle of confusion a little larger than the atom and for one three times larger.
#[test]
fn a_lit_blurred_atom_matches_the_reference() {
    for aperture in [8.0, 20.0] {
        let lens = Lens { aperture_radius: aperture, ..OUT_OF_FOCUS };
        let coverage = linear(&single_atom_shaded(DofMode::Coverage, lens, 1, Shading::Lit));
        let reference = linear(&single_atom_shaded(DofMode::Reference, lens, 1024, Shading::Lit));
        let worst = coverage
            .rgb
            .iter()
            .zip(&reference.rgb)
            .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
            .fold(0.0, f32::max);
        assert!(worst < 0.03, "aperture {aperture}: lit profile off by {worst}");
        let lit = reference.rgb.iter().filter(|p| p[0] > 0.01).count();
        assert!(lit > 1000, "the atom is in the picture: {lit} pixels");
    }
}

#[test]
fn the_reference_converges_to_the_same_profile() {
    let coverage = linear(&single_atom(DofMode::Coverage, OUT_OF_FOCUS, 1));
    let reference = linear(&single_atom(DofMode::Reference, OUT_OF_FOCUS, 256));
    let worst = coverage.rgb.iter().zip(&reference.rgb).map(|(a, b)| (a[0] - b[0]).abs()).fold(0.0, f32::max);
    assert!(worst < 0.03, "a single atom is exactly what the method models: {worst}");
    // With no aperture the reference is the sharp image.
    let pinhole = single_atom(DofMode::Reference, Lens { aperture_radius: 0.0, ..OUT_OF_FOCUS }, 4);
    assert_eq!(pinhole.rgba, single_atom(DofMode::Off, OUT_OF_FOCUS, 1).rgba);
}

#[test]
fn bevy_blur_matches_our_circle_of_confusion_on_one_atom() {
    // The blurred atom's extent in Bevy's bokeh equals ours (r + c) within a pixel or two.
    let extent = |frame: &FrameCapture| {
        let image = linear(frame);
        let centre = SIZE / 2;
        (centre..SIZE).filter(|&x| image.rgb[(centre * SIZE + x) as usize][0] > 0.004).count() as f32
    };
    let ours = extent(&single_atom(DofMode::Coverage, OUT_OF_FOCUS, 1));
    let bevy = extent(&single_atom(DofMode::BevyBokeh, OUT_OF_FOCUS, 1));
    let predicted = (1.7 + OUT_OF_FOCUS.coc_radius(100.0)) / pixel_size();
    assert!((ours - predicted).abs() <= 1.5, "ours {ours} vs {predicted}");
    assert!((bevy - predicted).abs() <= 0.2 * predicted, "bevy {bevy} vs {predicted}");
    let sharp = extent(&single_atom(DofMode::Off, OUT_OF_FOCUS, 1));
    assert!(bevy > sharp + 5.0, "Bevy blurs: {bevy} vs sharp {sharp}");
}

#[test]
fn coverage_is_close_to_the_reference_on_adenylate_kinase() {
    // The moderate standard view at a quarter of its pixels, against a 256-sample reference.
    let mut r = standard_view(640, 360);
    r.set_shading(Shading::Flat);
    let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
    let reference = render_linear(&mut r, DofMode::Reference, lens, 256);
    let coverage = render_linear(&mut r, DofMode::Coverage, lens, 1);
    let gaussian = render_linear(&mut r, DofMode::BevyGaussian, lens, 1);
    let (s, p) = (ssim(&coverage, &reference, None), psnr(&coverage, &reference, None));
    assert!(s > 0.96 && p > 28.1, "coverage SSIM {s}, PSNR {p}");
    assert!(s > ssim(&gaussian, &reference, None) - 0.01);
}

/// The selection tint and the focal-plane overlay are colours of the atoms themselves, so
/// every mode shows them: an in-focus atom turns pink when highlighted, and an atom behind
/// the focal plane takes the overlay's cyan wash.
#[test]
fn highlight_and_focal_plane_show_in_every_mode() {
    let lens = Lens { focus_distance: 100.0, aperture_radius: 3.0 };
    let front = Vec3::new(-3.0, 0.0, 0.0);
    let behind = Vec3::new(5.0, 0.0, -30.0);
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 100.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 20.0 };
    let pixel = |p: Vec3| look.project_to_pixel(p, bevy::math::Vec2::splat(SIZE as f32)).unwrap();
    let render = |mode: DofMode, highlight: bool, overlay: bool| {
        let mut r = HeadlessRenderer::new(SIZE, SIZE).unwrap();
        r.set_camera(&look).unwrap();
        r.set_shading(Shading::Flat);
        r.set_coloring(ColorScheme::Uniform([200; 3]));
        r.set_depth_of_field(Some(DepthOfFieldSettings { mode, lens, samples: 64, samples_per_frame: 64 })).unwrap();
        r.set_focal_plane_overlay(overlay);
        r.set_highlight(if highlight { vec![0] } else { vec![] });
        r.set_molecule(Molecule::new("two", atoms(&[(Element::C, front), (Element::C, behind)])));
        r.render().unwrap()
    };
    let at = |frame: &FrameCapture, p: bevy::math::Vec2| {
        let i = ((p.y as u32 * SIZE + p.x as u32) * 4) as usize;
        [frame.rgba[i] as i32, frame.rgba[i + 1] as i32, frame.rgba[i + 2] as i32]
    };
    for mode in [DofMode::Off, DofMode::Coverage, DofMode::Reference, DofMode::LensMask, DofMode::BevyGaussian] {
        let plain = render(mode, false, false);
        let tinted = render(mode, true, true);
        let (p, q) = (at(&plain, pixel(front)), at(&tinted, pixel(front)));
        assert!(q[0] > q[1] + 60 && p[0] - p[1] < 10, "{mode:?}: selected atom {p:?} -> {q:?}");
        let (p, q) = (at(&plain, pixel(behind)), at(&tinted, pixel(behind)));
        assert!(q[1] > q[0] + 20 && (p[1] - p[0]).abs() < 10, "{mode:?}: atom behind the plane {p:?} -> {q:?}");
    }
}

/// The lens-mask mode equals the accumulation reference with the same lens samples: same
/// lens points, same rays, nearest entry per sample, lit or flat, in the moderate standard
/// view and the strong one (lists of hundreds of fragments a pixel), with nothing degraded.
#[test]
fn lens_mask_equals_the_reference_with_the_same_samples() {
    let mut r = standard_view(320, 180);
    for (aperture, shading, samples) in [(10.0, Shading::Flat, 32), (10.0, Shading::Lit, 64), (30.0, Shading::Flat, 64)]
    {
        let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
        r.set_shading(shading);
        let (mask, differences, mean) = lens_mask_against_reference(&mut r, lens, samples);
        let case = format!("aperture {aperture}, {shading:?}, {samples} samples");
        // Under a quarter of an 8-bit step on average (docs/lens-mask.md: lens-mask equals the reference).
        assert!(mean < 0.25, "{case}: mean absolute difference {mean} of 255");
        // And nearly everywhere: a pixel where an atom some samples see is missing (a quad too
        // small for the rays that stray furthest) differs by several samples' worth. One sample
        // can go either way where its ray grazes a sphere (a fraction 1/N of the colour: up to
        // 50 of 255 over a black background at 32 samples), so a few pixels may differ by that.
        let off = differences.chunks(4).filter(|px| px[..3].iter().any(|&d| d > 12.0)).count();
        assert!(off <= 3, "{case}: {off} pixels differ by more than 12 of 255");
        let stats = mask.lens_mask.expect("a lens-mask frame counts its fragments");
        assert_eq!((stats.degraded_pixels, stats.lost_fragments), (0, 0), "{case}: {stats:?}");
        assert!(stats.fragments > 320 * 180 && stats.longest_list > 8, "{case}: {stats:?}");
        if aperture == 30.0 {
            assert!(stats.longest_list > 64, "lists longer than a resolve batch: {stats:?}");
        }
    }
}

/// A pool too small for the view (one fragment a pixel where the strong view needs about
/// eleven): the fragments that find it spent are counted and resolved as scalar coverage,
/// and the picture stays close to the exact one instead of losing its atoms.
#[test]
fn lens_mask_degrades_gracefully_when_its_pool_overflows() {
    let mut r = standard_view(320, 180);
    r.set_shading(Shading::Flat);
    let lens = Lens { focus_distance: 120.0, aperture_radius: 30.0 };
    r.set_depth_of_field(Some(DepthOfFieldSettings::new(DofMode::LensMask, lens, 64))).unwrap();
    let exact = r.render().unwrap();
    r.set_lens_mask_budget(Some(1));
    let starved = r.render().unwrap();
    let stats = starved.lens_mask.unwrap();
    let all = exact.lens_mask.unwrap().fragments;
    assert!(stats.lost_fragments > all / 2 && stats.degraded_pixels > 1000, "{stats:?} of {all} fragments");
    let (a, b) = (linear(&starved), linear(&exact));
    let p = psnr(&a, &b, None);
    assert!(p > 20.0 && p < 60.0, "PSNR {p} against the exact image");
    // Where the atoms are, they still are: no pixel of the exact image's molecule turns to
    // background.
    let lit = |f: &FrameCapture, i: usize| f.rgba[4 * i..4 * i + 3].iter().any(|&c| c > 8);
    let lost = (0..320 * 180).filter(|&i| lit(&exact, i) && !lit(&starved, i)).count();
    assert_eq!(lost, 0, "{lost} pixels lost their atoms");

    // Without a budget, a headless frame that lost fragments is drawn again with a larger
    // pool: twice the aperture needs more than the default 16 fragments a pixel.
    r.set_lens_mask_budget(None);
    let wide = Lens { aperture_radius: 60.0, ..lens };
    r.set_depth_of_field(Some(DepthOfFieldSettings {
        mode: DofMode::LensMask,
        lens: wide,
        samples: 64,
        samples_per_frame: 64,
    }))
    .unwrap();
    let grown = r.render().unwrap().lens_mask.unwrap();
    assert_eq!((grown.lost_fragments, grown.degraded_pixels), (0, 0), "{grown:?}");
    assert!(grown.fragments > 16 * 320 * 180, "{grown:?} fits the default pool: the test needs a denser view");
}

/// One atom: each pixel shows the fraction of the N lens points whose ray through the pixel's
/// focal-plane point meets the atom (counted here on the CPU), a multiple of 1/N that follows
/// the continuous coverage alpha(d). A pool of 4096 fragments a pixel outgrows the storage
/// binding limit, so the view is drawn in bands of a few rows each: banding is exercised too.
#[test]
fn lens_mask_coverage_of_one_atom_counts_the_lens_samples_that_see_it() {
    use molfocus::optics::fibonacci_disc;
    let (w, h) = (1024u32, 576u32);
    let mut r = HeadlessRenderer::new(w, h).unwrap();
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 100.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 5.0 };
    r.set_camera(&look).unwrap();
    r.set_shading(Shading::Flat);
    r.set_coloring(ColorScheme::Uniform([255; 3]));
    let samples = 64;
    let settings = DepthOfFieldSettings { mode: DofMode::LensMask, lens: OUT_OF_FOCUS, samples, samples_per_frame: 1 };
    r.set_depth_of_field(Some(settings)).unwrap();
    r.set_lens_mask_budget(Some(4096));
    r.set_molecule(Molecule::new("one", atoms(&[(Element::C, Vec3::ZERO)])));
    let frame = r.render().unwrap();
    assert_eq!(frame.lens_mask.map(|s| s.degraded_pixels), Some(0));
    let image = linear(&frame);
    let lens_points = fibonacci_disc(samples as usize);
    let (radius, c) = (1.7f64, OUT_OF_FOCUS.coc_radius(100.0));
    let size = bevy::math::Vec2::new(w as f32, h as f32);
    let (mut worst_alpha, mut exact, mut pixels) = (0.0f32, 0usize, 0usize);
    for x in (w / 2)..w {
        // The pixel's pinhole ray in view space (the camera looks down -z from +z), to its
        // focal-plane point q.
        let (_, dir) = super::support::pixel_ray(&look, size, x, h / 2);
        let q = dir * (OUT_OF_FOCUS.focus_distance as f64 / dir.z.abs());
        let seen = lens_points
            .iter()
            .filter(|p| {
                let origin = bevy::math::DVec3::new(p.x as f64, p.y as f64, 0.0) * OUT_OF_FOCUS.aperture_radius as f64;
                let d = (q - origin).normalize();
                // The atom at view depth 100: centre (0, 0, -100) in view space.
                let (hit, _) = super::support::ray_sphere(origin, d, bevy::math::DVec3::new(0.0, 0.0, -100.0), radius);
                hit.is_some()
            })
            .count();
        let expected = seen as f32 / samples as f32;
        let got = image.rgb[((h / 2) * w + x) as usize][0];
        // Up to the 8-bit sRGB step of the capture; a sample grazing the silhouette may fall
        // either way between f32 on the GPU and f64 here.
        let off = (got - expected).abs();
        assert!(off < 1.0 / samples as f32 + 0.006, "pixel {x}: {got}, {seen} of {samples} samples see the atom");
        exact += (off < 0.006) as usize;
        pixels += 1;
        let d = (q.x * 100.0 / OUT_OF_FOCUS.focus_distance as f64) as f32;
        worst_alpha = worst_alpha.max((expected - lens_coverage(d, radius as f32, c)).abs());
    }
    assert!(exact * 10 >= pixels * 9, "only {exact} of {pixels} pixels count exactly the samples that see the atom");
    // A 64-point pattern follows the continuous coverage within a few samples.
    assert!(worst_alpha <= 4.0 / samples as f32, "{worst_alpha}");
}

/// A blurred carbon ringed by hydrogens a little in front of it, whose centres lie behind its
/// front surface: the lens rays through its middle reach the hydrogens first from most of the
/// lens, so in the reference the carbon's grey shows there only mixed with their white. The
/// coverage mode must agree: its shells are depth-tested against the carbon's opaque core
/// where the lens rays they stop pass at their centroid (docs/method.md "Depth of a blurred
/// atom"). Tested at the pinhole ray's hit, or at the centre plane past the radius, they were
/// hidden behind the core, which then showed as a sharp grey disc (0.28 here against the
/// reference's 0.85): in a blurred protein, a scatter of dots.
#[test]
fn neighbours_in_front_blur_over_a_blurred_core() {
    let ring = (0..6).map(|k| {
        let angle = k as f32 * std::f32::consts::TAU / 6.0;
        (Element::H, Vec3::new(1.5 * angle.cos(), 1.5 * angle.sin(), 1.2))
    });
    let list: Vec<_> = std::iter::once((Element::C, Vec3::ZERO)).chain(ring).collect();
    // c = 4 x 20 / 80 = 1 Å at the atoms, 100 Å away: the carbon (1.7 Å) keeps a core.
    let lens = Lens { focus_distance: 80.0, aperture_radius: 4.0 };
    let mut r = HeadlessRenderer::new(SIZE, SIZE).unwrap();
    r.set_camera(&LookAt { eye: Vec3::new(0.0, 0.0, 100.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 8.0 })
        .unwrap();
    r.set_shading(Shading::Flat);
    r.set_molecule(Molecule::new("ring", atoms(&list)));
    let mut centre = |mode: DofMode, samples: u32| {
        let image = render_linear(&mut r, mode, lens, samples);
        // The mean of the middle 5 x 5 pixels (0.35 Å across, inside the 0.7 Å core).
        let middle = SIZE / 2 - 2..SIZE / 2 + 3;
        let sum: f32 = middle
            .clone()
            .flat_map(|y| middle.clone().map(move |x| (x, y)))
            .map(|(x, y)| image.rgb[(y * SIZE + x) as usize].iter().sum::<f32>() / 3.0)
            .sum();
        sum / 25.0
    };
    let (reference, coverage) = (centre(DofMode::Reference, 256), centre(DofMode::Coverage, 1));
    assert!((coverage - reference).abs() < 0.05, "middle: coverage {coverage}, reference {reference}");
}
