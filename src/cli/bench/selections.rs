//! `molfocus bench selections`: what atom selections cost. The parse time of each selection and
//! its evaluation on a protein in water (adk_oplsaa.pdb, 47,681 atoms) and on the water box
//! (132,303 atoms), the median and the fastest of several runs.

use super::data;
use crate::cli::stats::{median, ms};
use crate::selection::Selection;
use crate::structure::Structure;
use std::error::Error;
use std::time::{Duration, Instant};

/// Selections timed on each file: the two docs/benchmarks.md sets targets for first, then the
/// other kinds of word.
const CASES: &[(&str, &str)] = &[
    ("adk_oplsaa.pdb", "water and same residue as (within 5 of protein)"),
    ("water_box_gemmi.pdb.gz", "within 3 of index 0 to 9999"),
    ("adk_oplsaa.pdb", "protein and name CA"),
    ("adk_oplsaa.pdb", "sidechain and not hydrogen"),
    ("adk_oplsaa.pdb", "name \"C.*\" and resid 10 to 100"),
    ("adk_oplsaa.pdb", "exwithin 5 of resname ATP GLY and noh"),
    ("adk_oplsaa.pdb", "same residue as z > 10"),
    ("water_box_gemmi.pdb.gz", "water and x < 20"),
];

const RUNS: usize = 15;

fn timed<T>(mut f: impl FnMut() -> T) -> (Duration, Duration, T) {
    let mut last = None;
    let times: Vec<Duration> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            last = Some(std::hint::black_box(f()));
            start.elapsed()
        })
        .collect();
    let fastest = times.iter().min().copied().unwrap_or_default();
    (median(times), fastest, last.expect("RUNS > 0"))
}

pub fn run() -> Result<(), Box<dyn Error>> {
    let files: [(&str, Structure); 2] = [
        ("adk_oplsaa.pdb", data::load("adk_oplsaa.pdb")?.structure),
        ("water_box_gemmi.pdb.gz", data::load("writers/water_box_gemmi.pdb.gz")?.structure),
    ];
    println!("molfocus bench selections");
    println!();
    println!("{:<24} {:<52} {:>8} {:>9} {:>9} {:>9}", "file", "selection", "atoms", "parse us", "eval ms", "fastest");
    for &(file, text) in CASES {
        let structure = &files.iter().find(|(name, _)| *name == file).expect("a file of the table").1;
        let (parse, _, selection) = timed(|| text.parse::<Selection>());
        let selection = selection?;
        let (eval, fastest, atoms) = timed(|| selection.evaluate(structure));
        println!(
            "{file:<24} {text:<52} {:>8} {:>9.1} {:>9.2} {:>9.2}",
            atoms.len(),
            parse.as_secs_f64() * 1e6,
            ms(eval),
            ms(fastest)
        );
    }
    println!("(medians of {RUNS} runs and the fastest; one thread)");
    Ok(())
}
