//! `molfocus bench surface`: what a solvent-excluded surface costs to build (its signed
//! distance grid, `surface::ses`), at the default resolution for its size, with the 1.4 Å probe:
//! adenylate kinase (3,341 atoms), the protein of adk_oplsaa, copies of adenylate kinase tiled
//! to 10,000 and 30,000 atoms.

use super::data;
use crate::cli::stats::{median, ms};
use crate::selection::Selection;
use crate::structure::Structure;
use crate::surface::{default_resolution, ses};
use glam::Vec4;
use std::error::Error;
use std::time::{Duration, Instant};

/// The atoms' spheres: centre and van der Waals radius, Å.
fn spheres(structure: &Structure, atoms: impl Iterator<Item = usize>) -> Vec<Vec4> {
    atoms
        .map(|i| {
            let atom = &structure.atoms[i];
            atom.position.extend(atom.element.vdw_radius_angstrom())
        })
        .collect()
}

pub fn run() -> Result<(), Box<dyn Error>> {
    let adk = data::load("adk_open.pdb")?.structure;
    let solvated = data::load("adk_oplsaa.pdb")?.structure;
    let protein = "protein".parse::<Selection>()?.evaluate(&solvated);
    let cases = [
        ("adk_open.pdb".to_string(), spheres(&adk, 0..adk.atoms.len())),
        ("adk_oplsaa.pdb protein".to_string(), spheres(&solvated, protein.indices().map(|i| i as usize))),
        ("adk_open.pdb x 3".to_string(), {
            let tiled = adk.replicate(3);
            spheres(&tiled, 0..tiled.atoms.len())
        }),
        ("adk_open.pdb x 9".to_string(), {
            let tiled = adk.replicate(9);
            spheres(&tiled, 0..tiled.atoms.len())
        }),
    ];
    println!("molfocus bench surface (solvent-excluded, probe 1.4 Å; the grid's values on every core)");
    println!();
    println!(
        "{:<26} {:>8} {:>8} {:>12} {:>10} {:>9} {:>11}",
        "structure", "atoms", "grid Å", "grid points", "median ms", "fastest", "inside %"
    );
    for (name, atoms) in &cases {
        let spacing = default_resolution(atoms.len());
        let runs = if atoms.len() > 20_000 { 3 } else { 7 };
        let mut last = None;
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                last = Some(std::hint::black_box(ses::solvent_excluded(atoms, 1.4, spacing)));
                start.elapsed()
            })
            .collect();
        let field = last.expect("runs > 0")?;
        let fastest = times.iter().min().copied().unwrap_or_default();
        let inside = field.values.iter().filter(|v| **v < 0.0).count() as f64 / field.values.len() as f64;
        println!(
            "{name:<26} {:>8} {spacing:>8.1} {:>12} {:>10.1} {:>9.1} {:>11.1}",
            atoms.len(),
            field.values.len(),
            ms(median(times)),
            ms(fastest),
            100.0 * inside
        );
    }
    println!("(medians of 7 runs, 3 past 20,000 atoms, and the fastest)");
    Ok(())
}
