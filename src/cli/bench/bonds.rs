//! `molfocus bench --bonds`: what sticks cost. Bond perception from 3 thousand to a million
//! atoms, the bytes a bond takes, and the sharp frame of adk_oplsaa.pdb in each style against
//! its spheres frame, drawn in turn.

use super::data;
use super::suite::device_name;
use crate::cli::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::optics::LookAt;
use crate::primitive::cylinder::DrawnBond;
use crate::primitive::segment::GpuSegment;
use crate::representation::bonds::perceive;
use crate::representation::style::{Representation, Style};
use crate::scene::Molecule;
use crate::structure::{Loaded, Structure};
use std::error::Error;
use std::time::{Duration, Instant};

pub fn run((width, height): (u32, u32), frames: usize) -> Result<(), Box<dyn Error>> {
    println!("molfocus bench --bonds");
    println!();
    println!(
        "{:<32} {:>9} {:>9} {:>11} {:>9} {:>9}",
        "structure", "atoms", "bonds", "perceive ms", "fastest", "ns/atom"
    );
    let oplsaa = data::load("adk_oplsaa.pdb")?;
    let water = data::load("writers/water_box_gemmi.pdb.gz")?.structure;
    let million = oplsaa.structure.replicate(21);
    let inputs: [(&str, &Structure); 4] = [
        ("adk_open.pdb", &data::load("adk_open.pdb")?.structure),
        ("adk_oplsaa.pdb", &oplsaa.structure),
        ("water_box_gemmi.pdb.gz", &water),
        ("adk_oplsaa.pdb x 21", &million),
    ];
    for (name, structure) in inputs {
        let runs = if structure.atoms.len() > 200_000 { 3 } else { 7 };
        let mut bonds = 0;
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                bonds = std::hint::black_box(perceive(structure)).pairs.len();
                start.elapsed()
            })
            .collect();
        let fastest = times.iter().min().copied().unwrap_or_default();
        let time = median(times);
        let per_atom = time.as_secs_f64() * 1e9 / structure.atoms.len() as f64;
        println!(
            "{name:<32} {:>9} {bonds:>9} {:>11.1} {:>9.1} {per_atom:>9.0}",
            structure.atoms.len(),
            ms(time),
            ms(fastest)
        );
    }
    println!("(the median and the fastest of 7 runs, 3 for a million atoms)");
    println!(
        "bytes a bond: {} perceived + {} drawn on the CPU, {} on the GPU",
        size_of::<[u32; 2]>(),
        size_of::<DrawnBond>(),
        size_of::<GpuSegment>()
    );
    println!();
    let styles = Style::ALL.map(|base| Representation { base, ..Default::default() });
    style_frames("adk_oplsaa.pdb", oplsaa, &styles, (width, height), frames)
}

/// The sharp frame of each style (the first: spheres) against the first's, drawn in turn.
pub(super) fn style_frames(
    name: &str,
    loaded: Loaded,
    styles: &[Representation],
    (width, height): (u32, u32),
    frames: usize,
) -> Result<(), Box<dyn Error>> {
    let mut renderer = HeadlessRenderer::new(width, height)?;
    let (centre, radius) = loaded.structure.bounding_sphere().unwrap_or_default();
    let atoms = loaded.structure.atoms.len();
    renderer.set_camera(&LookAt::framing(centre, radius, 40.0, width as f32 / height as f32))?;
    renderer.set_molecule(Molecule::new(name, loaded));
    println!("sharp frames of {name} ({atoms} atoms) at {width}x{height} on {}", device_name(&mut renderer));
    println!("{:<16} {:>10} {:>10}", "style", "ms", "/ spheres");
    let mut times = vec![Vec::new(); styles.len()];
    renderer.set_benchmark_mode(true);
    for _ in 0..frames {
        for (style, times) in styles.iter().zip(&mut times) {
            renderer.set_style(style.clone());
            renderer.timed_frame();
            times.push(renderer.timed_frame());
        }
    }
    renderer.set_benchmark_mode(false);
    let medians: Vec<Duration> = times.into_iter().map(median).collect();
    for (style, time) in styles.iter().zip(&medians) {
        let ratio = time.as_secs_f64() / medians[0].as_secs_f64();
        println!("{:<16} {:>10.1} {ratio:>10.2}", style.texts().join(" "), ms(*time));
    }
    println!("(medians of {frames} rounds drawing each style in turn after one settling frame)");
    Ok(())
}
