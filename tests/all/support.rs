//! Shared test helpers: fixture paths, synthetic structures, an analytic ray caster.

use bevy::math::{DVec3, Vec2, Vec3};
use molfocus::optics::LookAt;
use molfocus::structure::{Element, Loaded, ShortName, StructureBuilder};
use std::path::PathBuf;
use std::process::{Command, Output};

pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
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
