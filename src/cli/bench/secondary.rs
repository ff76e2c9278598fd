//! `molfocus bench secondary`: what DSSP costs, on adenylate kinase (214 residues) and on
//! copies of it tiled to 10,000 residues and more.

use super::data;
use crate::cli::stats::{median, ms};
use crate::secondary::dssp;
use std::error::Error;
use std::time::{Duration, Instant};

pub fn run() -> Result<(), Box<dyn Error>> {
    let adk = data::load("adk_open.pdb")?.structure;
    println!("molfocus bench secondary (DSSP, one thread)");
    println!();
    println!("{:<24} {:>9} {:>10} {:>9} {:>11}", "structure", "residues", "median ms", "fastest", "us/residue");
    for copies in [1, 47, 141] {
        let structure = if copies == 1 { adk.clone() } else { adk.replicate(copies) };
        let runs = if copies > 50 { 5 } else { 15 };
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(dssp::assign(&structure));
                start.elapsed()
            })
            .collect();
        let fastest = times.iter().min().copied().unwrap_or_default();
        let time = median(times);
        let residues = structure.residues.len();
        println!(
            "{:<24} {residues:>9} {:>10.2} {:>9.2} {:>11.2}",
            format!("adk_open.pdb x {copies}"),
            ms(time),
            ms(fastest),
            time.as_secs_f64() * 1e6 / residues as f64
        );
    }
    println!("(medians of 15 runs, 5 past 10,000 residues, and the fastest)");
    Ok(())
}
