//! `molfocus info`: what a structure holds (chains, residues, hetero groups, waters, models,
//! frames), or what a selection selects in it, as text or JSON for scripts.

use super::io::{at_trajectory_frame, load_molecule};
use crate::annotate::DistanceSpec;
use crate::representation::cartoon;
use crate::scene::Molecule;
use crate::secondary::{SecondarySource, letters, secondary_structure};
use crate::selection::{Selection, chain_label, words};
use crate::structure::Structure;
use clap::Args;
use glam::Vec3;
use serde::Serialize;
use std::collections::BTreeMap;
use std::error::Error;
use std::path::{Path, PathBuf};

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
    /// The distance between two selections' centres (of one atom each: the atoms'), Å; with
    /// --traj, in every frame (the selections are taken on the structure, as MDAnalysis's
    /// static selections are; their atoms are followed through the frames).
    #[arg(long, num_args = 2, value_names = ["SEL1", "SEL2"])]
    distance: Option<Vec<String>>,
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
    /// Hetero residues (neither protein nor nucleic, nor water, nor a monatomic ion) by name,
    /// with their count.
    hetero: BTreeMap<String, usize>,
    waters: usize,
    /// Monatomic ions by residue name, with their count.
    ions: BTreeMap<String, usize>,
    /// `file` (its HELIX/SHEET records) or `dssp`.
    ss_source: &'static str,
    /// The periodic box the file states: a, b, c (Å), alpha, beta, gamma (degrees).
    cell: Option<[f32; 6]>,
}

/// `kinds`: each residue's [`Kind`].
fn contents(structure: &Structure, kinds: &[Kind], frames: Option<usize>, source: SecondarySource) -> Contents {
    let (secondary, source) = secondary_structure(structure, source);
    let (mut hetero, mut ions) = (BTreeMap::new(), BTreeMap::new());
    let mut waters = 0;
    for (index, residue) in structure.residues.iter().enumerate() {
        let name = residue.name.as_str();
        match kinds[index] {
            Kind::Water => waters += 1,
            Kind::Ion => *ions.entry(name.to_string()).or_insert(0) += 1,
            Kind::Other => *hetero.entry(name.to_string()).or_insert(0) += 1,
            Kind::Polymer => {}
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
        cell: structure.cell.map(|cell| cell.lengths_angles()),
        atoms: structure.atoms.len(),
        residues: structure.residues.len(),
        models: structure.model_count,
        frames,
        chains,
        hetero,
        waters,
        ions,
        ss_source: match source {
            SecondarySource::File => "file",
            SecondarySource::Dssp => "dssp",
        },
    }
}

/// What a residue is, for the summary: waters and ions are counted, not listed.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Polymer,
    Water,
    Ion,
    Other,
}

fn kind(structure: &Structure, index: usize) -> Kind {
    let residue = &structure.residues[index];
    let name = residue.name.as_str();
    // A CA-only trace's residues (and residues missing backbone atoms) are the polymer's.
    if words::is_protein(structure, residue)
        || words::is_nucleic(structure, residue)
        || cartoon::is_traced(structure, index as u32)
    {
        Kind::Polymer
    } else if words::WATER_NAMES.contains(&name) {
        Kind::Water
    } else if residue.atoms.len() == 1 && words::ION_NAMES.contains(&name) {
        Kind::Ion
    } else {
        Kind::Other
    }
}

/// `1 chain`, `2 chains`.
fn counted(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// `44101` as `44,101`: the solvent's counts, read at a glance.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The letters a line of the summary holds, so that no line passes 80 columns.
const SS_LINE: usize = 72;

/// The distance between two selections' centres, per frame.
#[derive(Serialize)]
struct Distances {
    /// Trajectory frames, from 1; none where the structure's own positions were measured.
    frames: Vec<usize>,
    /// Å, one a frame (one in all without a trajectory).
    distance: Vec<f32>,
}

/// `--distance SEL1 SEL2`: the centres' distance at the structure's positions, or (with
/// `--traj`) in every frame.
fn distances(
    molecule: &Molecule,
    selections: &[String],
    trajectory: Option<&Path>,
) -> Result<Distances, Box<dyn Error>> {
    let structure = &molecule.structure;
    let spec = DistanceSpec::parse(&selections[0], &selections[1]).map_err(|e| format!("--distance: {e}"))?;
    let distance = spec.resolve(structure).map_err(|e| format!("--distance: {e}"))?;
    let measure = |positions: &[Vec3]| distance.length(|i| positions[i as usize]) as f32;
    let Some(trajectory) = trajectory else {
        let positions: Vec<Vec3> = structure.atoms.iter().map(|a| a.position).collect();
        return Ok(Distances { frames: Vec::new(), distance: vec![measure(&positions)] });
    };
    let mut opened = molecule.open_trajectory(trajectory)?;
    let mut positions = Vec::new();
    let mut out = Distances { frames: Vec::new(), distance: Vec::new() };
    for frame in 0..opened.source.frame_count() {
        opened.source.read_frame(frame, &mut positions)?;
        out.frames.push(frame + 1);
        out.distance.push(measure(&positions));
    }
    Ok(out)
}

/// Prints the contents or the selection.
pub fn run(args: InfoArgs) -> Result<(), Box<dyn Error>> {
    let mut molecule = load_molecule(Some(&args.file))?;
    if let Some(selections) = &args.distance {
        let measured = distances(&molecule, selections, args.traj.as_deref())?;
        if args.json {
            println!("{}", serde_json::to_string(&measured)?);
        } else if measured.frames.is_empty() {
            println!("distance {:?} to {:?}: {:.3} Å", selections[0], selections[1], measured.distance[0]);
        } else {
            println!("frame  distance {:?} to {:?}, Å", selections[0], selections[1]);
            for (frame, d) in measured.frames.iter().zip(&measured.distance) {
                println!("{frame:>5}  {d:.3}");
            }
        }
        return Ok(());
    }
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
    let kinds: Vec<Kind> = (0..structure.residues.len()).map(|r| kind(structure, r)).collect();
    let contents = contents(structure, &kinds, frames, args.ss);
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
        // Waters and ions are counted; a chain's residues and secondary structure are the rest.
        let range = chain.residues.start as usize..chain.residues.end as usize;
        let kinds = &kinds[range.clone()];
        let kept: Vec<usize> = (0..kinds.len()).filter(|&i| !matches!(kinds[i], Kind::Water | Kind::Ion)).collect();
        let solvent = kinds.len() - kept.len();
        let label = chain_label(chain);
        if kept.is_empty() {
            println!(
                "  {label}: {} solvent residues (waters and ions), {} atoms",
                thousands(solvent),
                thousands(listed.atoms)
            );
            continue;
        }
        let numbers: Vec<i32> = kept.iter().map(|&i| listed.residues[i]).collect();
        let atoms: usize = kept.iter().map(|&i| structure.residues[range.start + i].atoms.len()).sum();
        let (first, last) = (numbers[0], numbers[numbers.len() - 1]);
        let and_solvent =
            if solvent > 0 { format!(", and {} solvent residues", thousands(solvent)) } else { String::new() };
        println!("  {label}: {} ({first} to {last}), {atoms} atoms{and_solvent}", counted(numbers.len(), "residue"));
        let polymer: Vec<char> = listed
            .ss
            .chars()
            .zip(kinds)
            .filter(|(_, kind)| **kind == Kind::Polymer)
            .map(|(letter, _)| letter)
            .collect();
        for (k, line) in polymer.chunks(SS_LINE).enumerate() {
            let source = if k == 0 { format!(" ({})", contents.ss_source) } else { String::new() };
            println!("    {}{source}", line.iter().collect::<String>());
        }
    }
    let hetero: Vec<String> = contents.hetero.iter().map(|(name, n)| format!("{name} x{n}")).collect();
    println!("  hetero residues: {}", if hetero.is_empty() { "none".to_string() } else { hetero.join(", ") });
    let waters = (contents.waters > 0).then(|| format!("{} waters", thousands(contents.waters)));
    let ions = contents.ions.iter().map(|(name, n)| format!("{} {name}", thousands(*n)));
    let solvent: Vec<String> = waters.into_iter().chain(ions).collect();
    println!("  solvent: {}", if solvent.is_empty() { "none".to_string() } else { solvent.join(", ") });
    if let Some([a, b, c, alpha, beta, gamma]) = contents.cell {
        println!("  periodic box: {a:.3} x {b:.3} x {c:.3} Å, angles {alpha:.2} {beta:.2} {gamma:.2} degrees");
    }
    Ok(())
}
