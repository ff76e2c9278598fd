//! Which atoms the cartoon's curve runs through: each polymer chain's trace atoms (CA; P for
//! nucleic acids) in runs without a gap, each residue's piece of secondary structure and the
//! atoms that orient its ribbon. Worked out per structure and style.

use super::*;
use crate::selection::words::{is_nucleic, is_protein};
use crate::structure::{Element, SecondaryStructure, Structure};
use glam::Vec3;

/// The longest CA-CA distance that joins two residues, Å (trans 3.8, cis 2.9); longer is a
/// chain break.
pub(super) const MAX_CA_STEP: f32 = 4.5;
/// The longest P-P distance that joins two nucleotides, Å (about 6-7 in a helix).
pub(super) const MAX_P_STEP: f32 = 8.0;

/// What part of the secondary structure a residue draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece {
    /// H, G, I.
    Helix,
    /// E (an isolated bridge, B, is drawn as coil, as ChimeraX and PyMOL draw it).
    Strand,
    /// Everything else, and nucleic acids.
    Coil,
}

impl Piece {
    pub(super) fn of(secondary: SecondaryStructure) -> Piece {
        match secondary {
            s if s.is_helix() => Piece::Helix,
            SecondaryStructure::Strand => Piece::Strand,
            _ => Piece::Coil,
        }
    }

    pub(super) fn section(self) -> Section {
        match self {
            Piece::Helix | Piece::Strand => Section::RIBBON,
            Piece::Coil => Section::COIL,
        }
    }
}

/// One stretch of a chain the curve runs through without a break.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TraceRun {
    /// The trace atom of each residue, in chain order (structure indices).
    pub atoms: Vec<u32>,
    /// Each residue's piece.
    pub pieces: Vec<Piece>,
    /// Each residue's C and O, whose C=O bond lies across its ribbon (along a helix's axis, in
    /// a sheet's plane), as ChimeraX and Mol* orient ribbons; a run where a residue lacks
    /// them (a CA-only trace, nucleic acids) has none, and its ribbon lies across the curve's
    /// bends instead.
    pub guides: Vec<[u32; 2]>,
}

/// The curve's control atoms: runs of consecutive residues whose trace atoms are close enough
/// to be joined.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// The runs, chain by chain.
    pub runs: Vec<TraceRun>,
    /// Per nucleotide on the curve, its P and its sugar's C4': where a tether joins bases drawn
    /// beside the tube to it, as ChimeraX tethers them.
    pub tethers: Vec<[u32; 2]>,
}

/// The atom a residue's curve runs through, and the longest step to the next one: CA for a
/// protein residue (or a residue of the file's polymer records that has one, as a CA-only
/// trace does), P for a nucleotide.
pub(super) fn trace_atom(structure: &Structure, residue: u32) -> Option<(u32, f32)> {
    let r = &structure.residues[residue as usize];
    let named = |name: &str| {
        (r.atoms.start..r.atoms.end).find(|&i| {
            let atom = &structure.atoms[i as usize];
            atom.name.as_str() == name && atom.element != Element::CA
        })
    };
    let hetero = structure.atoms.get(r.atoms.start as usize).is_some_and(|a| a.hetero);
    if (is_protein(structure, r) || !hetero)
        && let Some(ca) = named("CA")
    {
        return Some((ca, MAX_CA_STEP));
    }
    if is_nucleic(structure, r) {
        return named("P").map(|p| (p, MAX_P_STEP));
    }
    None
}

/// A protein residue's C and O (by structure index).
pub(super) fn carbonyl(structure: &Structure, residue: u32) -> Option<[u32; 2]> {
    let r = &structure.residues[residue as usize];
    let named = |name: &str| (r.atoms.start..r.atoms.end).find(|&i| structure.atoms[i as usize].name.as_str() == name);
    Some([named("C")?, named("O")?])
}

/// Whether the cartoon's curve runs through residue `residue`: a protein residue, a nucleotide
/// with its P, or a polymer residue of a CA-only trace (or one missing backbone atoms), which
/// VMD's rule alone would call hetero.
pub fn is_traced(structure: &Structure, residue: u32) -> bool {
    trace_atom(structure, residue).is_some()
}

impl Trace {
    /// The trace through the residues whose trace atom `drawn` takes (by structure index),
    /// with their secondary structure (by residue index). A residue without a trace atom, or
    /// too far from the previous one, ends a run.
    pub fn new(structure: &Structure, secondary: &[SecondaryStructure], drawn: impl Fn(u32) -> bool) -> Trace {
        let mut runs = Vec::new();
        let mut tethers = Vec::new();
        for chain in &structure.chains {
            let mut run = TraceRun::default();
            let mut previous: Option<(Vec3, f32)> = None;
            for residue in chain.residues.clone() {
                let here = trace_atom(structure, residue).filter(|&(atom, _)| drawn(atom));
                let Some((atom, step)) = here else {
                    runs.extend((!run.atoms.is_empty()).then(|| std::mem::take(&mut run)));
                    previous = None;
                    continue;
                };
                let position = structure.atoms[atom as usize].position;
                // A protein residue after a nucleotide (or the reverse) changes the step.
                if previous.is_some_and(|(p, s)| s != step || p.distance(position) > step) {
                    runs.push(std::mem::take(&mut run));
                }
                run.atoms.push(atom);
                run.guides.extend(carbonyl(structure, residue));
                run.pieces.push(Piece::of(secondary.get(residue as usize).copied().unwrap_or_default()));
                if step == MAX_P_STEP {
                    let r = &structure.residues[residue as usize];
                    let sugar = (r.atoms.start..r.atoms.end)
                        .find(|&i| matches!(structure.atoms[i as usize].name.as_str(), "C4'" | "C4*"));
                    tethers.extend(sugar.map(|sugar| [atom, sugar]));
                }
                previous = Some((position, step));
            }
            runs.extend((!run.atoms.is_empty()).then_some(run));
        }
        // A run's guides are all its residues' or none.
        for run in &mut runs {
            if run.guides.len() != run.atoms.len() {
                run.guides.clear();
            }
        }
        Trace { runs, tethers }
    }

    /// Every trace atom.
    pub fn atoms(&self) -> impl Iterator<Item = u32> + '_ {
        self.runs.iter().flat_map(|run| run.atoms.iter().copied())
    }
}
