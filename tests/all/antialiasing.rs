//! Supersampling: images without staircases. The supersampled image is close to one sampled
//! far more finely, and the reference gets the same from its lens samples at no extra cost.

use super::support::{linear, standard_view};
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::Lens;
use molfocus::pixels::quality::psnr;
use molfocus::render::{DepthOfFieldSettings, DofMode, FrameCapture, Shading};

fn sharp(r: &mut HeadlessRenderer, factor: u32) -> FrameCapture {
    r.set_supersample(factor).unwrap();
    r.render().unwrap()
}

#[test]
fn supersampled_images_approach_the_finely_sampled_one() {
    let mut r = standard_view(160, 90);
    r.set_shading(Shading::Flat);
    let truth = linear(&sharp(&mut r, 8));
    let (plain, smooth) = (sharp(&mut r, 1), sharp(&mut r, 3));
    assert_eq!((smooth.width, smooth.height), (160, 90));
    let (p1, p3) = (psnr(&linear(&plain), &truth, None), psnr(&linear(&smooth), &truth, None));
    assert!(p3 > p1 + 6.0, "PSNR against 8 x 8 samples: {p1:.1} dB plain, {p3:.1} dB at 3 x 3");
    // Edges blend: far more distinct colours than the staircase's.
    let colours = |f: &FrameCapture| f.rgba.chunks(4).collect::<std::collections::HashSet<_>>().len();
    assert!(colours(&smooth) > 2 * colours(&plain), "{} vs {}", colours(&smooth), colours(&plain));
}

/// A pinhole reference whose samples look through points spread over each pixel is the
/// antialiased sharp image: supersampling for the price of the samples it takes anyway.
#[test]
fn the_reference_antialiases_with_its_lens_samples() {
    let mut r = standard_view(160, 90);
    r.set_shading(Shading::Flat);
    let truth = linear(&sharp(&mut r, 8));
    let plain = linear(&sharp(&mut r, 1));
    let lens = Lens { focus_distance: 120.0, aperture_radius: 0.0 };
    r.set_depth_of_field(Some(DepthOfFieldSettings::new(DofMode::Reference, lens, 64))).unwrap();
    r.set_supersample(1).unwrap();
    let unjittered = r.render().unwrap();
    r.set_supersample(3).unwrap();
    let jittered = r.render().unwrap();
    assert_eq!((jittered.width, jittered.height), (160, 90));
    let (p0, pj) = (psnr(&linear(&unjittered), &truth, None), psnr(&linear(&jittered), &truth, None));
    assert!((p0 - psnr(&plain, &truth, None)).abs() < 0.5, "without jitter the pinhole reference is the sharp image");
    assert!(pj > p0 + 6.0, "PSNR against 8 x 8 samples: {p0:.1} dB unjittered, {pj:.1} dB jittered");
}

/// Lens-mask jitters its samples as the reference does, so antialiased it still equals the
/// antialiased reference with the same samples, and is as smooth.
#[test]
fn lens_mask_antialiases_as_the_reference_does() {
    let mut r = standard_view(320, 180);
    r.set_shading(Shading::Lit);
    r.set_supersample(3).unwrap();
    let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
    let render = |r: &mut HeadlessRenderer, mode| {
        r.set_depth_of_field(Some(DepthOfFieldSettings::new(mode, lens, 64))).unwrap();
        r.render().unwrap()
    };
    let (reference, mask) = (render(&mut r, DofMode::Reference), render(&mut r, DofMode::LensMask));
    assert_eq!((mask.width, mask.height), (320, 180), "jittered, not rendered larger");
    let mean = mask.rgba.iter().zip(&reference.rgba).map(|(a, b)| (*a as f64 - *b as f64).abs()).sum::<f64>()
        / mask.rgba.len() as f64;
    assert!(mean < 0.25, "mean absolute difference {mean} of 255");
    let stats = mask.lens_mask.expect("a lens-mask frame counts its fragments");
    assert_eq!((stats.degraded_pixels, stats.lost_fragments), (0, 0), "{stats:?}");
    // And it is not the unjittered picture.
    r.set_supersample(1).unwrap();
    let plain = render(&mut r, DofMode::LensMask);
    assert!(plain.rgba != mask.rgba);
}
