//! `molfocus bench cartoon`: what the cartoon costs. Its trace (once per structure and style)
//! and its tube and ribbons (every trajectory frame) on adenylate kinase (214 residues) and on
//! copies of it tiled to about 3,000 residues, and the sharp cartoon frame of adk_open.pdb
//! against its spheres frame, drawn in turn.

use super::bonds::style_frames;
use super::data;
use crate::cli::stats::{median, ms};
use crate::representation::cartoon::{Cartoon, Trace};
use crate::representation::style::{Representation, Style};
use crate::secondary::{SecondarySource, secondary_structure};
use std::error::Error;
use std::time::{Duration, Instant};

/// The median of `runs` timings of `work`.
fn timed(runs: usize, mut work: impl FnMut()) -> Duration {
    median(
        (0..runs)
            .map(|_| {
                let start = Instant::now();
                work();
                start.elapsed()
            })
            .collect::<Vec<_>>(),
    )
}

pub fn run(size: (u32, u32), frames: usize) -> Result<(), Box<dyn Error>> {
    let adk = data::load("adk_open.pdb")?;
    println!("molfocus bench cartoon (one thread)");
    println!();
    println!(
        "{:<24} {:>9} {:>9} {:>10} {:>10} {:>12}",
        "structure", "residues", "nodes", "trace ms", "build ms", "build us/res"
    );
    for copies in [1, 14] {
        let structure = if copies == 1 { adk.structure.clone() } else { adk.structure.replicate(copies) };
        let secondary = secondary_structure(&structure, SecondarySource::File).0;
        let mut trace = Trace::default();
        let trace_time = timed(15, || trace = std::hint::black_box(Trace::new(&structure, &secondary, |_| true)));
        let mut cartoon = Cartoon::default();
        let position = |a: u32| structure.atoms[a as usize].position;
        let build_time = timed(15, || std::hint::black_box(&mut cartoon).build(&trace, position));
        let residues: usize = trace.runs.iter().map(|r| r.atoms.len()).sum();
        println!(
            "{:<24} {residues:>9} {:>9} {:>10.3} {:>10.3} {:>12.2}",
            format!("adk_open.pdb x {copies}"),
            cartoon.nodes.len(),
            ms(trace_time),
            ms(build_time),
            build_time.as_secs_f64() * 1e6 / residues as f64
        );
    }
    println!("(medians of 15 runs; the cartoon is rebuilt every frame, the trace when the style changes)");
    println!();
    let styles = [Style::Spheres, Style::Cartoon].map(|base| Representation { base, ..Default::default() });
    style_frames("adk_open.pdb", adk, &styles, size, frames)
}
