//! Ambient occlusion on the real renderer: it darkens, and every depth-of-field mode shades it
//! alike (lens-mask still equals the reference, an in-focus atom is the sharp pass, a blurred
//! occluded atom is the reference's), and each trajectory frame gets its own.

use super::support::{atoms, linear, standard_view};
use bevy::math::Vec3;
use molfocus::headless::HeadlessRenderer;
use molfocus::occlusion::OcclusionSettings;
use molfocus::optics::{Lens, LookAt};
use molfocus::render::{DepthOfFieldSettings, DofMode, FrameCapture, Shading};
use molfocus::scene::{ColorScheme, Molecule};
use molfocus::structure::Element;

const ON: OcclusionSettings = OcclusionSettings { enabled: true, radius_angstrom: 5.0, strength: 1.0 };
const OFF: OcclusionSettings = OcclusionSettings { enabled: false, ..ON };

fn settings(mode: DofMode, lens: Lens, samples: u32) -> Option<DepthOfFieldSettings> {
    (mode != DofMode::Off).then_some(DepthOfFieldSettings::new(mode, lens, samples))
}

/// Two white carbons 0.2 Å apart side by side, 100 Å in front of the eye (0.176 Å a pixel,
/// centres at pixels 89.8 and 110.2 of row 100): each shadows the side of the other that
/// faces it.
fn pair(mode: DofMode, lens: Lens, samples: u32, shading: Shading, occlusion: OcclusionSettings) -> FrameCapture {
    let mut r = HeadlessRenderer::new(200, 200).unwrap();
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 100.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 20.0 };
    r.set_camera(&look).unwrap();
    r.set_shading(shading);
    r.set_coloring(ColorScheme::Uniform([255; 3]));
    r.set_ambient_occlusion(occlusion);
    r.set_depth_of_field(settings(mode, lens, samples)).unwrap();
    let (a, b) = (Vec3::new(-1.8, 0.0, 0.0), Vec3::new(1.8, 0.0, 0.0));
    r.set_molecule(Molecule::new("pair", atoms(&[(Element::C, a), (Element::C, b)])));
    r.render().unwrap()
}

fn mean_luminance(frame: &FrameCapture) -> f64 {
    let image = linear(frame);
    image.rgb.iter().map(|p| (p[0] + p[1] + p[2]) as f64 / 3.0).sum::<f64>() / image.rgb.len() as f64
}

#[test]
fn occlusion_darkens_the_facing_sides_and_nothing_else() {
    let lens = Lens { focus_distance: 100.0, aperture_radius: 0.0 };
    let plain = pair(DofMode::Off, lens, 1, Shading::Flat, OFF);
    let shaded = pair(DofMode::Off, lens, 1, Shading::Flat, ON);
    let (a, b) = (linear(&plain), linear(&shaded));
    // Flat and unoccluded, every covered pixel is white; occluded, none is brighter, the gap
    // between the atoms is darkest and their outer sides stay white.
    assert!(a.rgb.iter().zip(&b.rgb).all(|(p, q)| q[0] <= p[0] + 1e-6));
    let at = |image: &molfocus::pixels::quality::LinearImage, x: u32| image.rgb[(100 * 200 + x) as usize][0];
    let (inner, outer) = (at(&b, 97).max(at(&b, 103)), at(&b, 82).min(at(&b, 118)));
    assert!(inner < 0.9 && outer > 0.97, "inner {inner}, outer {outer}");
    assert!(mean_luminance(&shaded) < mean_luminance(&plain) - 1.0e-4);
}

#[test]
fn an_occluded_atom_in_focus_is_the_sharp_pass_in_coverage() {
    let in_focus = Lens { focus_distance: 100.0, aperture_radius: 8.0 };
    for shading in [Shading::Flat, Shading::Lit] {
        let sharp = pair(DofMode::Off, in_focus, 1, shading, ON);
        let coverage = pair(DofMode::Coverage, in_focus, 1, shading, ON);
        assert!(sharp.rgba == coverage.rgba, "{shading:?}");
    }
}

/// The occlusion is linear in the normal, so the lens-averaged shading averages it exactly:
/// against the 1024-sample reference, a blurred occluded pair is as close as an unoccluded
/// one (what remains is the method's own error where the two shells overlap).
#[test]
fn a_blurred_occluded_pair_matches_the_reference() {
    let lens = Lens { focus_distance: 80.0, aperture_radius: 8.0 };
    let error = |shading, occlusion| {
        let coverage = linear(&pair(DofMode::Coverage, lens, 1, shading, occlusion));
        let reference = linear(&pair(DofMode::Reference, lens, 1024, shading, occlusion));
        let differences = coverage.rgb.iter().zip(&reference.rgb).map(|(a, b)| (a[0] - b[0]).abs());
        let mean = differences.clone().map(f64::from).sum::<f64>() / coverage.rgb.len() as f64;
        (mean, differences.fold(0.0, f32::max))
    };
    for shading in [Shading::Flat, Shading::Lit] {
        let ((mean, worst), (plain_mean, plain_worst)) = (error(shading, ON), error(shading, OFF));
        assert!(
            mean < plain_mean + 0.001 && worst < plain_worst + 0.02,
            "{shading:?}: mean {mean}, worst {worst}; unoccluded {plain_mean}, {plain_worst}"
        );
    }
}

#[test]
fn lens_mask_equals_the_reference_with_occlusion() {
    let mut r = standard_view(320, 180);
    r.set_ambient_occlusion(ON);
    for (shading, samples) in [(Shading::Flat, 32), (Shading::Lit, 64)] {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        r.set_shading(shading);
        let mut render = |mode| {
            r.set_depth_of_field(settings(mode, lens, samples)).unwrap();
            r.render().unwrap()
        };
        let reference = render(DofMode::Reference);
        let mask = render(DofMode::LensMask);
        let mean = mask.rgba.iter().zip(&reference.rgba).map(|(a, b)| (*a as f64 - *b as f64).abs()).sum::<f64>()
            / mask.rgba.len() as f64;
        assert!(mean < 0.25, "{shading:?}: mean absolute difference {mean} of 255");
    }
}

/// Headless renders work the occlusion out in the frame that shows the atoms: moving them
/// gives the picture a fresh renderer makes of them where they are.
#[test]
fn each_frame_of_moving_atoms_has_its_own_occlusion() {
    let loaded = molfocus::structure::load_path(&super::support::data("adk_open.pdb")).unwrap();
    let moved: Vec<Vec3> =
        loaded.structure.atoms.iter().map(|a| if a.residue % 2 == 0 { a.position * 1.1 } else { a.position }).collect();
    let mut r = standard_view(160, 90);
    r.set_shading(Shading::Flat);
    r.set_ambient_occlusion(ON);
    let before = r.render().unwrap();
    r.set_atom_positions(&moved).unwrap();
    let after = r.render().unwrap();
    let mut structure = loaded.structure.clone();
    for (atom, &p) in structure.atoms.iter_mut().zip(&moved) {
        atom.position = p;
    }
    let mut fresh = standard_view(160, 90);
    fresh.set_shading(Shading::Flat);
    fresh.set_ambient_occlusion(ON);
    let moved_loaded = molfocus::structure::Loaded { structure, ..loaded };
    fresh.set_molecule(Molecule::new("adk moved", moved_loaded));
    assert!(after.rgba != before.rgba);
    assert!(after.rgba == fresh.render().unwrap().rgba);
}

/// The reference accumulates its samples once per scene: switching occlusion on is a new scene.
#[test]
fn the_reference_starts_afresh_when_occlusion_changes() {
    let mut r = standard_view(160, 90);
    r.set_shading(Shading::Flat);
    let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
    r.set_depth_of_field(settings(DofMode::Reference, lens, 16)).unwrap();
    let plain = r.render().unwrap();
    r.set_ambient_occlusion(ON);
    let occluded = r.render().unwrap();
    assert!(mean_luminance(&occluded) < mean_luminance(&plain) - 0.002);
}

/// The window works occlusion out on a worker thread: the frames go on meanwhile, and the
/// result, once there, is the one worked out in the frame.
#[test]
fn occlusion_from_the_worker_thread_is_the_immediate_one() {
    let immediate = {
        let mut r = standard_view(160, 90);
        r.set_ambient_occlusion(ON);
        r.render().unwrap()
    };
    let mut r = standard_view(160, 90);
    r.world_mut().insert_resource(molfocus::scene::WorkTiming::Background);
    r.set_ambient_occlusion(ON);
    let arrived = (0..200).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(10));
        r.render().unwrap().rgba == immediate.rgba
    });
    assert!(arrived, "the worker's occlusion reached the screen");
}

/// Off (the default), occlusion costs nothing per frame: moving the atoms (trajectory
/// playback) does not touch the occlusion or upload it again.
#[test]
fn moving_atoms_without_occlusion_leaves_it_alone() {
    let loaded = molfocus::structure::load_path(&super::support::data("adk_open.pdb")).unwrap();
    let moved: Vec<Vec3> = loaded.structure.atoms.iter().map(|a| a.position * 1.01).collect();
    let mut r = standard_view(80, 45);
    r.set_ambient_occlusion(OFF);
    r.render().unwrap();
    let occlusion = |r: &mut HeadlessRenderer| r.world_mut().resource::<molfocus::scene::AtomRevision>().occlusion;
    let before = occlusion(&mut r);
    r.set_atom_positions(&moved).unwrap();
    r.render().unwrap();
    assert_eq!(occlusion(&mut r), before);
    r.set_ambient_occlusion(ON);
    r.render().unwrap();
    assert!(occlusion(&mut r) > before, "switched on, it is worked out");
}
