//! Shared test helpers: fixture paths, synthetic structures, an analytic ray caster.

use bevy::math::{DVec3, Vec2, Vec3};
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{Lens, LookAt};
use molfocus::pixels::quality::LinearImage;
use molfocus::render::{DepthOfFieldSettings, DofMode, FrameCapture};
use molfocus::scene::Molecule;
use molfocus::structure::{Element, Loaded, ShortName, StructureBuilder};
use std::path::PathBuf;
use std::process::{Command, Output};

pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// An ATOM record of a fixture as its columns give it, read without the project's reader.
pub struct PdbColumns {
    /// The atom name, trimmed (columns 13-16).
    pub name: String,
    /// The residue number (columns 23-26).
    pub residue: i32,
    /// Columns 31-54, Å.
    pub position: Vec3,
}

/// Every ATOM record of a PDB fixture, in file order.
pub fn pdb_columns(name: &str) -> Vec<PdbColumns> {
    let text = std::fs::read_to_string(data(name)).unwrap();
    let number = |l: &str, from: usize, to: usize| l[from..to].trim().parse::<f32>().unwrap();
    text.lines()
        .filter(|l| l.starts_with("ATOM"))
        .map(|l| PdbColumns {
            name: l[12..16].trim().to_string(),
            residue: l[22..26].trim().parse().unwrap(),
            position: Vec3::new(number(l, 30, 38), number(l, 38, 46), number(l, 46, 54)),
        })
        .collect()
}

/// Atoms of the given elements at the given positions, each in its own residue and chain (so
/// that chain colouring tells them apart).
pub fn atoms(list: &[(Element, Vec3)]) -> Loaded {
    let mut b = StructureBuilder::default();
    for (i, &(element, position)) in list.iter().enumerate() {
        b.begin_chain(&format!("{}", (b'A' + i as u8) as char));
        b.begin_residue(ShortName::new("LIG"), i as i32 + 1, None);
        b.push_atom(ShortName::new(element.symbol()), element, position, 0.0, true);
    }
    Loaded { structure: b.finish(1), format: molfocus::structure::Format::Pdb, warnings: vec![] }
}

/// The pinhole ray through the centre of pixel (x, y) of an image of `size`: origin and unit
/// direction, in world space (f64, independent of the shaders' arithmetic).
pub fn pixel_ray(look: &LookAt, size: Vec2, x: u32, y: u32) -> (DVec3, DVec3) {
    let aspect = size.x as f64 / size.y as f64;
    let tan = ((look.fov_y_degrees as f64).to_radians() * 0.5).tan();
    let ndc_x = (x as f64 + 0.5) / size.x as f64 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f64 + 0.5) / size.y as f64 * 2.0;
    let forward = (look.target - look.eye).as_dvec3().normalize();
    let right = forward.cross(look.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let dir = (forward + right * ndc_x * tan * aspect + up * ndc_y * tan).normalize();
    (look.eye.as_dvec3(), dir)
}

/// Where `point` projects on an image of `size` through `look`'s pinhole camera, pixels from
/// the top left (f64, independent of the renderer's matrices).
pub fn project(look: &LookAt, size: Vec2, point: Vec3) -> (f64, f64) {
    let forward = (look.target - look.eye).as_dvec3().normalize();
    let right = forward.cross(look.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let v = (point - look.eye).as_dvec3();
    let tan = ((look.fov_y_degrees as f64).to_radians() * 0.5).tan();
    let (x, y) = (v.dot(right) / (v.dot(forward) * tan), v.dot(up) / (v.dot(forward) * tan));
    let aspect = size.x as f64 / size.y as f64;
    ((x / aspect + 1.0) * 0.5 * size.x as f64, (1.0 - y) * 0.5 * size.y as f64)
}

/// Entry distance along the ray and the miss margin (closest approach minus radius, negative
/// inside the silhouette), for a sphere.
pub fn ray_sphere(origin: DVec3, dir: DVec3, centre: DVec3, radius: f64) -> (Option<f64>, f64) {
    let oc = centre - origin;
    let t = oc.dot(dir);
    let closest = (oc - dir * t).length();
    let margin = closest - radius;
    let hit = (margin < 0.0).then(|| t - (radius * radius - closest * closest).sqrt());
    (hit, margin)
}

/// Size of a pixel in Å at distance `depth` along the view.
pub fn pixel_size(look: &LookAt, height: u32, depth: f64) -> f64 {
    look.pixel_size_at(depth as f32, height as f32) as f64
}

/// Runs the molfocus binary.
pub fn molfocus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_molfocus")).args(args).output().expect("the binary runs")
}

/// Runs the binary and expects exit code 1 and these words on stderr, never a panic.
pub fn fails_with(args: &[&str], needles: &[&str]) {
    let out = molfocus(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "{args:?}: expected {needle:?} in {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A frame in linear light.
pub fn linear(frame: &FrameCapture) -> LinearImage {
    LinearImage::from_srgb8(&frame.rgba, frame.width, frame.height)
}

/// adk_open.pdb in the standard views' camera (docs/method.md), at this size.
pub fn standard_view(width: u32, height: u32) -> HeadlessRenderer {
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let mut r = HeadlessRenderer::new(width, height).unwrap();
    let look = LookAt {
        eye: Vec3::new(-3.7, 9.6, 134.3),
        target: Vec3::new(-3.7, 9.6, 14.3),
        up: Vec3::Y,
        fov_y_degrees: 40.0,
    };
    r.set_camera(&look).unwrap();
    r.set_molecule(Molecule::new("adk", loaded));
    r
}

/// `r`'s frame in `mode` through `lens`, in linear light.
pub fn render_linear(r: &mut HeadlessRenderer, mode: DofMode, lens: Lens, samples: u32) -> LinearImage {
    r.set_depth_of_field(Some(DepthOfFieldSettings::new(mode, lens, samples))).unwrap();
    linear(&r.render().unwrap())
}

/// `r`'s lens-mask frame through `lens`, the absolute differences of its bytes from the
/// reference's with the same samples, and their mean.
pub fn lens_mask_against_reference(
    r: &mut HeadlessRenderer,
    lens: Lens,
    samples: u32,
) -> (FrameCapture, Vec<f64>, f64) {
    let mut render = |mode| {
        r.set_depth_of_field(Some(DepthOfFieldSettings::new(mode, lens, samples))).unwrap();
        r.render().unwrap()
    };
    let reference = render(DofMode::Reference);
    let mask = render(DofMode::LensMask);
    let differences: Vec<f64> =
        mask.rgba.iter().zip(&reference.rgba).map(|(a, b)| (*a as f64 - *b as f64).abs()).collect();
    let mean = differences.iter().sum::<f64>() / differences.len() as f64;
    (mask, differences, mean)
}

/// The pixels of a PNG that are not the black background: width, height and the mask.
pub fn covered(png: &[u8]) -> (u32, u32, Vec<bool>) {
    let image = image::load_from_memory(png).unwrap().to_rgba8();
    let mask = image.pixels().map(|p| p.0[..3].iter().any(|&c| c > 0)).collect();
    (image.width(), image.height(), mask)
}

/// Intersection over union of two masks.
pub fn iou(a: &[bool], b: &[bool]) -> f64 {
    let both = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let either = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    both as f64 / either.max(1) as f64
}
