//! `molfocus info`: what a structure holds (chains, residues, hetero groups, waters, models,
//! frames), or what a selection selects in it, as text or JSON for scripts.

use super::io::{at_trajectory_frame, load_molecule};
use crate::representation::cartoon;
use crate::secondary::{SecondarySource, letters, secondary_structure};
use crate::selection::{Selection, chain_label, words};
use crate::structure::Structure;
use clap::Args;
use serde::Serialize;
use std::collections::BTreeMap;
use std::error::Error;
use std::path::PathBuf;

/// `molfocus info`: a structure's contents, or a selection's atoms.
#[derive(Args)]
pub struct InfoArgs {
    /// Structure file.
    file: PathBuf,
    /// Trajectory of the structure, for `--frame` (and its frame count).
    #[arg(long, value_name = "TRAJ")]
    traj: Option<PathBuf>,
    /// Trajectory frame whose positions the selection sees (`within`, `z > 10`), from 1.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    frame: Option<i64>,
    /// Count what this selection selects (VMD's language: `protein and name CA`).
    #[arg(long, value_name = "SEL")]
    select: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Where the secondary structure comes from: the file's records (DSSP where it has none),
    /// or DSSP whatever the file says.
    #[arg(long, value_enum, default_value_t = SecondarySource::File)]
    ss: SecondarySource,
}

/// What a selection selects.
#[derive(Serialize)]
struct Selected {
    atoms: usize,
    residues: usize,
    /// 0-based atom indices in file order.
    indices: Vec<u32>,
}

/// One chain of a structure's contents.
#[derive(Serialize)]
struct ChainContents {
    id: String,
    segid: String,
    atoms: usize,
    /// The residue numbers, in file order.
    residues: Vec<i32>,
    /// One DSSP letter a residue (`H G I E B T S`, `-` for coil).
    ss: String,
}

/// What a structure holds.
#[derive(Serialize)]
struct Contents {
    atoms: usize,
    residues: usize,
    models: usize,
    frames: Option<usize>,
    chains: Vec<ChainContents>,
    /// Hetero residues (neither protein nor nucleic, nor water) by name, with their count.
    hetero: BTreeMap<String, usize>,
    waters: usize,
    /// `file` (its HELIX/SHEET records) or `dssp`.
    ss_source: &'static str,
}

fn contents(structure: &Structure, frames: Option<usize>, source: SecondarySource) -> Contents {
    let (secondary, source) = secondary_structure(structure, source);
    let mut hetero = BTreeMap::new();
    let mut waters = 0;
    for (index, residue) in structure.residues.iter().enumerate() {
        let name = residue.name.as_str();
        // A CA-only trace's residues (and residues missing backbone atoms) are the polymer's.
        let polymer = words::is_protein(structure, residue)
            || words::is_nucleic(structure, residue)
            || cartoon::is_traced(structure, index as u32);
        if words::WATER_NAMES.contains(&name) {
            waters += 1;
        } else if !polymer {
            *hetero.entry(name.to_string()).or_insert(0) += 1;
        }
    }
    let chains = structure
        .chains
        .iter()
        .map(|chain| {
            let residues = &structure.residues[chain.residues.start as usize..chain.residues.end as usize];
            ChainContents {
                id: chain.id.clone(),
                segid: chain.segment.clone(),
                atoms: residues.iter().map(|r| r.atoms.len()).sum(),
                residues: residues.iter().map(|r| r.number).collect(),
                ss: letters(&secondary[chain.residues.start as usize..chain.residues.end as usize]),
            }
        })
        .collect();
    Contents {
        atoms: structure.atoms.len(),
        residues: structure.residues.len(),
        models: structure.model_count,
        frames,
        chains,
        hetero,
        waters,
        ss_source: match source {
            SecondarySource::File => "file",
            SecondarySource::Dssp => "dssp",
        },
    }
}

/// `1 chain`, `2 chains`.
fn counted(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// Prints the contents or the selection.
pub fn run(args: InfoArgs) -> Result<(), Box<dyn Error>> {
    let mut molecule = load_molecule(Some(&args.file))?;
    let frames = match &args.traj {
        Some(trajectory) => {
            Some(crate::trajectory::open(trajectory, molecule.structure.atoms.len())?.source.frame_count())
        }
        None => None,
    };
    if let Some(frame) = args.frame {
        let trajectory = args.traj.as_deref().unwrap_or(&args.file);
        molecule = at_trajectory_frame(molecule, trajectory, frame)?;
    }
    let structure = &molecule.structure;
    if let Some(text) = &args.select {
        // The words helix, sheet and coil read the source asked for.
        let molecule = molecule.clone().with_secondary(args.ss);
        let structure = &molecule.structure;
        let selection: Selection = text.parse().map_err(|e| format!("--select: {e}"))?;
        let atoms = selection.evaluate(structure);
        let selected = Selected {
            atoms: atoms.len(),
            residues: atoms.residues(structure).len(),
            indices: atoms.indices().collect(),
        };
        if args.json {
            println!("{}", serde_json::to_string(&selected)?);
        } else if selected.atoms == 0 {
            println!("selection {text:?} selects no atom of {}", molecule.name);
        } else {
            println!(
                "selection {text:?}: {} atoms in {} residues of {}",
                selected.atoms, selected.residues, molecule.name
            );
        }
        return Ok(());
    }
    let contents = contents(structure, frames, args.ss);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&contents)?);
        return Ok(());
    }
    let frames = contents.frames.map_or(String::new(), |f| format!(", {f} trajectory frames"));
    println!(
        "{}: {}, {}, {}, {}{frames}",
        molecule.name,
        counted(contents.atoms, "atom"),
        counted(contents.residues, "residue"),
        counted(contents.chains.len(), "chain"),
        counted(contents.models, "model")
    );
    for (chain, listed) in structure.chains.iter().zip(&contents.chains) {
        let (first, last) =
            (listed.residues.first().copied().unwrap_or(0), listed.residues.last().copied().unwrap_or(0));
        println!(
            "  {}: {} residues ({first} to {last}), {} atoms",
            chain_label(chain),
            listed.residues.len(),
            listed.atoms
        );
        println!("    {} ({})", listed.ss, contents.ss_source);
    }
    let hetero: Vec<String> = contents.hetero.iter().map(|(name, n)| format!("{name} x{n}")).collect();
    println!("  hetero residues: {}", if hetero.is_empty() { "none".to_string() } else { hetero.join(", ") });
    println!("  waters: {}", contents.waters);
    Ok(())
}
