//! `molfocus bench --occlusion`: what ambient occlusion costs. The time to work it out on the
//! CPU for molecules from 3 thousand to a million atoms, and the frame time of every mode with
//! and without it in the standard views, lit and flat.

use super::data;
use super::suite::{STANDARD_EYE, STANDARD_TARGET, STANDARD_VIEWS, device_name, reference, settings};
use crate::cli::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::occlusion::OcclusionSettings;
use crate::optics::{Lens, LookAt};
use crate::render::{DofMode, Shading};
use crate::scene::Molecule;
use crate::structure::Structure;
use bevy::math::{Vec3, Vec4};
use std::error::Error;
use std::time::{Duration, Instant};

pub fn run((width, height): (u32, u32), frames: usize) -> Result<(), Box<dyn Error>> {
    let settings_on = OcclusionSettings { enabled: true, ..OcclusionSettings::default() };
    // The work splits over the threads in equal parts, so its time scales with their number.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("molfocus bench --occlusion (radius {} Å, {threads} threads)", settings_on.radius_angstrom);
    println!();
    println!("{:<36} {:>9} {:>9} {:>9} {:>9}", "structure", "atoms", "AO ms", "fastest", "ns/atom");
    let oplsaa = data::load("adk_oplsaa.pdb")?.structure;
    let million = oplsaa.replicate(21);
    let inputs: [(&str, Structure); 4] = [
        ("adk_open.pdb", data::load("adk_open.pdb")?.structure),
        ("adk_oplsaa.pdb", oplsaa),
        ("water_box_gemmi.pdb.gz", data::load("writers/water_box_gemmi.pdb.gz")?.structure),
        ("adk_oplsaa.pdb x 21", million),
    ];
    for (name, structure) in &inputs {
        let spheres: Vec<Vec4> =
            structure.atoms.iter().map(|a| a.position.extend(a.element.vdw_radius_angstrom())).collect();
        let runs = if spheres.len() > 200_000 { 3 } else { 7 };
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(settings_on.packed(&spheres));
                start.elapsed()
            })
            .collect();
        let fastest = times.iter().min().copied().unwrap_or_default();
        let time = median(times);
        println!(
            "{name:<36} {:>9} {:>9.1} {:>9.1} {:>9.0}",
            spheres.len(),
            ms(time),
            ms(fastest),
            time.as_secs_f64() * 1e9 / spheres.len() as f64
        );
    }
    println!(
        "(the median and the fastest of 7 runs, 3 for a million atoms: other work on a shared machine only ever slows a run down, so the fastest is the steadier figure)"
    );
    println!();
    frame_costs((width, height), frames, settings_on)
}

/// Each mode's frame with and without occlusion, in the standard views.
fn frame_costs((width, height): (u32, u32), frames: usize, on: OcclusionSettings) -> Result<(), Box<dyn Error>> {
    let adk = Molecule::new("adk_open.pdb", data::load("adk_open.pdb")?);
    let mut renderer = HeadlessRenderer::new(width, height)?;
    renderer.set_molecule(adk);
    renderer.set_camera(&LookAt { eye: STANDARD_EYE, target: STANDARD_TARGET, up: Vec3::Y, fov_y_degrees: 40.0 })?;
    println!("frame times at {width}x{height} on {}, ms without / with occlusion (ratio)", device_name(&mut renderer));
    println!(
        "{:<9} {:<5} {:>20} {:>20} {:>20} {:>20}",
        "view", "light", "sharp", "coverage", "lens-mask 64", "reference 16"
    );
    for (view, aperture) in STANDARD_VIEWS {
        let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
        for shading in [Shading::Flat, Shading::Lit] {
            renderer.set_shading(shading);
            let mut cells = Vec::new();
            for (mode, samples) in
                [(DofMode::Off, 1), (DofMode::Coverage, 1), (DofMode::LensMask, 64), (DofMode::Reference, 16)]
            {
                let (off, with) = with_and_without(&mut renderer, on, lens, (mode, samples), frames)?;
                cells.push(format!("{:.1} / {:.1} ({:.2})", ms(off), ms(with), with.as_secs_f64() / off.as_secs_f64()));
            }
            let light = if shading == Shading::Lit { "lit" } else { "flat" };
            println!("{view:<9} {light:<5} {:>20} {:>20} {:>20} {:>20}", cells[0], cells[1], cells[2], cells[3]);
        }
    }
    println!(
        "(medians of {frames} rounds drawing a frame without and one with occlusion in turn, so that the ratios hold while the machine's speed drifts; the reference accumulated over one frame, {} rounds; occlusion's own CPU time is not in these)",
        reference_rounds(frames)
    );
    Ok(())
}

/// The reference accumulates all its samples in a frame, a slow one on a CPU rasterizer.
fn reference_rounds(frames: usize) -> usize {
    frames.div_ceil(2)
}

/// Median frame times of one mode without and with occlusion, drawn in turn. The occlusion is
/// worked out and uploaded after each switch, before the timing starts.
fn with_and_without(
    renderer: &mut HeadlessRenderer,
    on: OcclusionSettings,
    lens: Lens,
    (mode, samples): (DofMode, u32),
    frames: usize,
) -> Result<(Duration, Duration), Box<dyn Error>> {
    let mut times = [Vec::new(), Vec::new()];
    let switches = [OcclusionSettings { enabled: false, ..on }, on];
    if mode == DofMode::Reference {
        for _ in 0..reference_rounds(frames) {
            for (occlusion, times) in switches.into_iter().zip(&mut times) {
                renderer.set_ambient_occlusion(occlusion);
                renderer.update_main_world();
                times.push(reference(renderer, lens, samples)?.0);
            }
        }
    } else {
        renderer.set_depth_of_field(settings(mode, lens, samples))?;
        renderer.render()?;
        renderer.set_benchmark_mode(true);
        for _ in 0..frames {
            for (occlusion, times) in switches.into_iter().zip(&mut times) {
                renderer.set_ambient_occlusion(occlusion);
                renderer.timed_frame();
                times.push(renderer.timed_frame());
            }
        }
        renderer.set_benchmark_mode(false);
    }
    let [off, with] = times.map(median);
    Ok((off, with))
}
