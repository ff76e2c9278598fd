//! `molfocus bench --occlusion`: what ambient occlusion costs. The time to work it out on the
//! CPU for molecules from 3 thousand to a million atoms, and the frame time of every mode with
//! and without it in the standard views, lit and flat.

use super::{data, toggle};
use crate::cli::stats::{median, ms};
use crate::occlusion::OcclusionSettings;
use crate::structure::Structure;
use bevy::math::Vec4;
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
    let note = "occlusion's own CPU time is not in these";
    toggle::frame_costs((width, height), frames, "occlusion", note, &mut |renderer, on| {
        renderer.set_ambient_occlusion(OcclusionSettings { enabled: on, ..settings_on });
        Ok(())
    })
}
