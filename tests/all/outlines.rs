//! Outlines as halos: a sharp outline one pixel wide where the depth steps, none where it does
//! not; lens-mask equal to the reference with them, coverage close to it.

use super::support::{atoms, lens_mask_against_reference, render_linear, standard_view};
use bevy::math::{Vec2, Vec3};
use molfocus::headless::{Background, HeadlessRenderer};
use molfocus::optics::{DofMode, Lens, LookAt, Outline};
use molfocus::pixels::quality::ssim;
use molfocus::render::{FrameCapture, Shading};
use molfocus::scene::{ColorScheme, Molecule};
use molfocus::structure::Element;

const SIZE: u32 = 200;

fn look() -> LookAt {
    LookAt { eye: Vec3::new(0.0, 0.0, 60.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 30.0 }
}

/// Flat red carbons on white, sharp, one sample a pixel, outlined as asked.
fn render(list: &[(Element, Vec3)], outline: Option<Outline>) -> FrameCapture {
    let mut r = HeadlessRenderer::new(SIZE, SIZE).unwrap();
    r.set_camera(&look()).unwrap();
    r.set_shading(Shading::Flat);
    r.set_coloring(ColorScheme::Uniform([255, 0, 0]));
    r.set_background(Background::Color([255; 3]));
    r.set_ambient_occlusion(molfocus::occlusion::OcclusionSettings { enabled: false, ..Default::default() });
    r.set_outline(outline).unwrap();
    r.set_molecule(Molecule::new("outlined", atoms(list)));
    r.render().unwrap()
}

fn is_outline(frame: &FrameCapture, x: u32, y: u32) -> bool {
    frame.pixel(x, y)[..3] == [0, 0, 0]
}

/// Around a sphere on the background the outline is one pixel wide at the default width (the
/// rows and columns through its centre each cross it twice, one pixel each; all around, the
/// outline's area is its perimeter's length), and the sphere is where it was.
#[test]
fn a_sharp_outline_is_one_pixel_wide_around_the_molecule() {
    let sphere = [(Element::C, Vec3::ZERO)];
    let plain = render(&sphere, None);
    let outlined = render(&sphere, Some(Outline::DEFAULT));
    let centre = look().project_to_pixel(Vec3::ZERO, Vec2::splat(SIZE as f32)).unwrap();
    let (cx, cy) = (centre.x as u32, centre.y as u32);
    assert_eq!((0..SIZE).filter(|&x| is_outline(&outlined, x, cy)).count(), 2, "across the row");
    assert_eq!((0..SIZE).filter(|&y| is_outline(&outlined, cx, y)).count(), 2, "down the column");
    let red = |f: &FrameCapture| (0..SIZE * SIZE).filter(|i| f.pixel(i % SIZE, i / SIZE) == [255, 0, 0, 255]).count();
    assert_eq!(red(&plain), red(&outlined), "the outline lies outside the sphere");
    // The sphere's silhouette, a circle of R = f tan(asin(r / D)) pixels, and the ring one
    // pixel wide outside it, π ((R + 1)² - R²) pixels.
    let f = SIZE as f64 / (2.0 * (look().fov_y_degrees as f64 / 2.0).to_radians().tan());
    let r = Element::C.vdw_radius_angstrom() as f64;
    let silhouette = f * (r / 60.0).asin().tan();
    let ring = (0..SIZE * SIZE).filter(|i| is_outline(&outlined, i % SIZE, i / SIZE)).count() as f64;
    let annulus = std::f64::consts::PI * (2.0 * silhouette + 1.0);
    assert!((ring / annulus - 1.0).abs() < 0.12, "{ring} outline pixels against an annulus of {annulus:.1}");
}

/// Between two atoms at nearly one depth there is no outline; where one stands well in front of
/// the other there is, as ChimeraX draws silhouettes at depth jumps.
#[test]
fn an_outline_marks_a_depth_jump_and_not_a_contact() {
    let pair = |dz: f32| [(Element::C, Vec3::new(-1.2, 0.0, 0.0)), (Element::C, Vec3::new(1.2, 0.0, dz))];
    let between = |frame: &FrameCapture| {
        let (a, b) = (
            look().project_to_pixel(Vec3::new(-1.2, 0.0, 0.0), Vec2::splat(SIZE as f32)).unwrap(),
            look().project_to_pixel(Vec3::new(1.2, 0.0, 0.0), Vec2::splat(SIZE as f32)).unwrap(),
        );
        (a.x as u32..b.x as u32).filter(|&x| is_outline(frame, x, a.y as u32)).count()
    };
    assert_eq!(between(&render(&pair(0.3), Some(Outline::DEFAULT))), 0, "no outline where the depth barely steps");
    assert!(
        between(&render(&pair(-4.0), Some(Outline::DEFAULT))) >= 1,
        "an outline where the front atom's edge stands 4 Å before the other"
    );
}

/// Lens-mask equals the reference with outlines in the moderate and the strong standard view
/// (the halos are geometry every lens ray meets as it truly does).
#[test]
fn lens_mask_equals_the_reference_with_outlines() {
    let mut r = standard_view(320, 180);
    r.set_outline(Some(Outline::DEFAULT)).unwrap();
    for (aperture, shading) in [(10.0, Shading::Lit), (30.0, Shading::Flat)] {
        r.set_shading(shading);
        let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
        let (mask, differences, mean) = lens_mask_against_reference(&mut r, lens, 32);
        assert!(mean < 0.25, "aperture {aperture}: mean absolute difference {mean} of 255");
        let stats = mask.lens_mask.expect("a lens-mask frame counts its fragments");
        assert_eq!((stats.degraded_pixels, stats.lost_fragments), (0, 0), "{stats:?}");
        let off = differences.chunks(4).filter(|px| px[..3].iter().any(|&d| d > 12.0)).count();
        assert!(off <= 3, "aperture {aperture}: {off} pixels differ by more than 12 of 255");
    }
}

/// Coverage blurs the halos as the reference does: in the strong standard view its SSIM
/// against the 256-sample reference with outlines is within 0.005 of its SSIM without (0.9445
/// flat, 0.954 lit: the method's own error, not the outlines').
#[test]
fn coverage_with_outlines_is_close_to_the_reference() {
    let mut r = standard_view(640, 360);
    let lens = Lens { focus_distance: 120.0, aperture_radius: 30.0 };
    for shading in [Shading::Flat, Shading::Lit] {
        r.set_shading(shading);
        let mut score = |outline| {
            r.set_outline(outline).unwrap();
            let reference = render_linear(&mut r, DofMode::Reference, lens, 256);
            let coverage = render_linear(&mut r, DofMode::Coverage, lens, 1);
            ssim(&coverage, &reference, None)
        };
        let (without, with) = (score(None), score(Some(Outline::DEFAULT)));
        eprintln!("{shading:?}: coverage SSIM {without:.4} without outlines, {with:.4} with");
        assert!(with > without - 0.005, "{shading:?}: coverage SSIM {with} with outlines, {without} without");
    }
}
