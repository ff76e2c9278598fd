//! DSSP (Kabsch & Sander 1983) as mkdssp 4.x computes it: backbone hydrogen bonds from the
//! electrostatic energy `E = 0.084 * 332 * (1/r_ON + 1/r_CH - 1/r_OH - 1/r_CN)` kcal/mol (a
//! bond where E < -0.5), the amide H placed 1 Å from N opposite the previous carbonyl; n-turns;
//! helices H (alpha), G (3-10) and I (pi, preferred over alpha as mkdssp 4 prefers it); bridges
//! and ladders (with bulges) for E and B; turns T and bends S (CA kappa angle over 70°).
//! Candidate pairs come from the shared spatial grid (CA atoms within 9 Å), so the cost is
//! linear in the residues.

use crate::spatial::Grid;
use crate::structure::{SecondaryStructure, Structure};
use glam::{DVec3, Vec3, Vec4};
use std::ops::ControlFlow;

/// Hydrogen bonds weaker than this do not count, kcal/mol.
const MAX_HBOND_ENERGY: f64 = -0.5;
/// Energies are clamped to this floor, kcal/mol.
const MIN_HBOND_ENERGY: f64 = -9.9;
/// `0.084 * 332`: the partial charges (0.42 e, 0.20 e) times the unit conversion.
const COUPLING: f64 = 27.888;
/// Closer than this an atom pair is a clash, taken as the strongest bond, Å.
const MIN_DISTANCE: f64 = 0.5;
/// Residues whose CA atoms are farther apart than this cannot bond, Å.
const MAX_CA_DISTANCE: f64 = 9.0;
/// A C-N distance over this breaks the chain, Å.
const MAX_PEPTIDE_BOND: f64 = 2.5;
/// A CA kappa angle over this is a bend, degrees.
const BEND_ANGLE: f64 = 70.0;

/// One residue with a complete backbone.
struct Backbone {
    /// Its index in the structure.
    residue: usize,
    n: DVec3,
    ca: DVec3,
    c: DVec3,
    o: DVec3,
    /// The amide hydrogen; none for proline and after a chain break.
    h: Option<DVec3>,
    /// A break (another chain, or a peptide bond too long) lies before this residue.
    break_before: bool,
}

/// The two strongest bonds a residue's NH donates (to carbonyls of other residues).
#[derive(Clone, Copy)]
struct Acceptors([(usize, f64); 2]);

impl Default for Acceptors {
    fn default() -> Self {
        Acceptors([(usize::MAX, 0.0); 2])
    }
}

impl Acceptors {
    fn offer(&mut self, acceptor: usize, energy: f64) {
        if energy < self.0[0].1 {
            self.0[1] = self.0[0];
            self.0[0] = (acceptor, energy);
        } else if energy < self.0[1].1 {
            self.0[1] = (acceptor, energy);
        }
    }

    fn bonds(&self, acceptor: usize) -> bool {
        self.0.iter().any(|&(a, e)| a == acceptor && e < MAX_HBOND_ENERGY)
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum HelixFlag {
    None,
    Start,
    End,
    StartAndEnd,
    Middle,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum BridgeKind {
    Parallel,
    Antiparallel,
}

struct Ladder {
    kind: BridgeKind,
    i: Vec<usize>,
    j: std::collections::VecDeque<usize>,
}

fn atom(structure: &Structure, positions: &[Vec3], residue: usize, names: &[&str]) -> Option<DVec3> {
    let range = &structure.residues[residue].atoms;
    names.iter().find_map(|name| {
        (range.start..range.end)
            .find(|&i| structure.atoms[i as usize].name.as_str() == *name)
            .map(|i| positions[i as usize].as_dvec3())
    })
}

fn backbones(structure: &Structure, positions: &[Vec3]) -> Vec<Backbone> {
    let mut out: Vec<Backbone> = Vec::new();
    for (index, residue) in structure.residues.iter().enumerate() {
        let atom = |names: &[&str]| atom(structure, positions, index, names);
        let (Some(n), Some(ca), Some(c), Some(o)) =
            (atom(&["N"]), atom(&["CA"]), atom(&["C"]), atom(&["O", "OT1", "O1", "OC1"]))
        else {
            continue;
        };
        let previous = out.last().filter(|p| {
            structure.residues[p.residue].chain == residue.chain
                && index == p.residue + 1
                && p.c.distance(n) <= MAX_PEPTIDE_BOND
        });
        let h = match previous {
            Some(p) if residue.name.as_str() != "PRO" => Some(n + (p.c - p.o).normalize_or_zero()),
            _ => None,
        };
        let break_before = previous.is_none();
        out.push(Backbone { residue: index, n, ca, c, o, h, break_before });
    }
    out
}

/// mkdssp's energy, rounded to 0.001 kcal/mol as its DSSP-compatible output rounds it.
fn energy(donor: &Backbone, acceptor: &Backbone) -> Option<f64> {
    let h = donor.h?;
    let (ho, hc, nc, no) =
        (h.distance(acceptor.o), h.distance(acceptor.c), donor.n.distance(acceptor.c), donor.n.distance(acceptor.o));
    let e = if ho < MIN_DISTANCE || hc < MIN_DISTANCE || nc < MIN_DISTANCE || no < MIN_DISTANCE {
        MIN_HBOND_ENERGY
    } else {
        COUPLING * (1.0 / no + 1.0 / hc - 1.0 / ho - 1.0 / nc)
    };
    Some(((e * 1000.0).round() / 1000.0).max(MIN_HBOND_ENERGY))
}

/// `b - a` as mkdssp's unsigned arithmetic has it: huge where `b < a`.
fn gap(b: usize, a: usize) -> usize {
    b.checked_sub(a).unwrap_or(usize::MAX)
}

/// DSSP's assignment for every residue of `structure`, by residue index; residues without a
/// complete backbone (N, CA, C, O) are coil and split their chain.
pub fn assign(structure: &Structure) -> Vec<SecondaryStructure> {
    let positions: Vec<Vec3> = structure.atoms.iter().map(|a| a.position).collect();
    assign_positions(structure, &positions)
}

/// DSSP's assignment with the atoms at `positions` (structure order): a trajectory frame's
/// (`--ss-per-frame`). Positions that are not one per atom are an error naming both counts.
pub fn assign_at(structure: &Structure, positions: &[Vec3]) -> Result<Vec<SecondaryStructure>, String> {
    if positions.len() != structure.atoms.len() {
        return Err(format!("DSSP: {} positions for the structure's {} atoms", positions.len(), structure.atoms.len()));
    }
    Ok(assign_positions(structure, positions))
}

/// [`assign_at`] of positions known to be one per atom: mkdssp's phases in its order.
fn assign_positions(structure: &Structure, positions: &[Vec3]) -> Vec<SecondaryStructure> {
    let residues = backbones(structure, positions);
    let mut out = vec![SecondaryStructure::Coil; structure.residues.len()];
    if residues.is_empty() {
        return out;
    }
    let breaks = Breaks::of(&residues);
    let bonds = hydrogen_bonds(&residues);
    let turns = Turns::of(&breaks, &bonds);
    let mut ss = vec![SecondaryStructure::Coil; residues.len()];
    let ladders = join_across_bulges(ladders(&breaks, &bonds), &breaks);
    mark_ladders(&ladders, &mut ss);
    mark_helices(&turns, &mut ss);
    mark_turns_and_bends(&residues, &breaks, &turns, &mut ss);
    for (k, residue) in residues.iter().enumerate() {
        out[residue.residue] = ss[k];
    }
    out
}

/// Where the chain breaks (another chain, or a peptide bond too long), as counts: `k[j]`
/// breaks lie before residues `0..j`.
struct Breaks(Vec<usize>);

impl Breaks {
    fn of(residues: &[Backbone]) -> Self {
        let mut breaks = vec![0usize; residues.len() + 1];
        for (k, residue) in residues.iter().enumerate() {
            breaks[k + 1] = breaks[k] + residue.break_before as usize;
        }
        Self(breaks)
    }

    /// Whether residues `i..=j` are one unbroken run.
    fn unbroken(&self, i: usize, j: usize) -> bool {
        i <= j && self.0[j + 1] == self.0[i + 1]
    }
}

/// Each residue's two strongest NH -> O bonds (mkdssp's `CalculateHBondEnergies`), between
/// residues whose CA atoms lie within 9 Å, and who donates to whom.
struct HydrogenBonds {
    acceptors: Vec<Acceptors>,
    /// `donors[a]`: the residues whose NH bonds the carbonyl of `a`.
    donors: Vec<Vec<usize>>,
}

impl HydrogenBonds {
    /// Whether the NH of `donor` bonds the carbonyl of `acceptor`.
    fn bond(&self, donor: usize, acceptor: usize) -> bool {
        self.acceptors[donor].bonds(acceptor)
    }
}

fn hydrogen_bonds(residues: &[Backbone]) -> HydrogenBonds {
    let n = residues.len();
    let mut acceptors = vec![Acceptors::default(); n];
    let centres: Vec<Vec4> = residues.iter().map(|r| r.ca.as_vec3().extend(0.0)).collect();
    let grid = Grid::new(&centres, MAX_CA_DISTANCE as f32);
    let mut near = Vec::new();
    for i in 0..n {
        near.clear();
        grid.near(residues[i].ca.as_vec3(), MAX_CA_DISTANCE as f32, |run, first| {
            near.extend((first..first + run.len()).map(|slot| grid.indices[slot] as usize).filter(|&j| j > i));
            ControlFlow::Continue(())
        });
        near.sort_unstable();
        for &j in &near {
            if residues[i].ca.distance(residues[j].ca) >= MAX_CA_DISTANCE {
                continue;
            }
            if let Some(e) = energy(&residues[i], &residues[j]) {
                acceptors[i].offer(j, e);
            }
            if j != i + 1
                && let Some(e) = energy(&residues[j], &residues[i])
            {
                acceptors[j].offer(i, e);
            }
        }
    }
    let mut donors = vec![Vec::new(); n];
    for (donor, bonds) in acceptors.iter().enumerate() {
        for &(acceptor, e) in &bonds.0 {
            if acceptor != usize::MAX && e < MAX_HBOND_ENERGY {
                donors[acceptor].push(donor);
            }
        }
    }
    HydrogenBonds { acceptors, donors }
}

/// The n-turns for n = 3, 4, 5 (mkdssp's helix flags): a turn at i where the carbonyl of i
/// bonds the NH of i + n; i is marked its start, i + n its end, the residues between it.
struct Turns([Vec<HelixFlag>; 3]);

impl Turns {
    fn of(breaks: &Breaks, bonds: &HydrogenBonds) -> Self {
        let n = bonds.acceptors.len();
        let mut flags = [vec![HelixFlag::None; n], vec![HelixFlag::None; n], vec![HelixFlag::None; n]];
        for stride in 3..=5usize {
            let flags = &mut flags[stride - 3];
            for i in 0..n.saturating_sub(stride) {
                if breaks.unbroken(i, i + stride) && bonds.bond(i + stride, i) {
                    flags[i + stride] = HelixFlag::End;
                    for flag in &mut flags[i + 1..i + stride] {
                        if *flag == HelixFlag::None {
                            *flag = HelixFlag::Middle;
                        }
                    }
                    flags[i] = if flags[i] == HelixFlag::End { HelixFlag::StartAndEnd } else { HelixFlag::Start };
                }
            }
        }
        Self(flags)
    }

    /// Whether an n-turn starts at `i`.
    fn starts(&self, stride: usize, i: usize) -> bool {
        matches!(self.0[stride - 3][i], HelixFlag::Start | HelixFlag::StartAndEnd)
    }
}

/// Bridges (mkdssp's `CalculateBetaSheets`, Kabsch & Sander's rules; x -> y: the carbonyl of x
/// bonds the NH of y): i and j bridge in parallel where (i-1 -> j and j -> i+1) or (j-1 -> i
/// and i -> j+1), antiparallel where (i -> j and j -> i) or (i-1 -> j+1 and j-1 -> i+1);
/// consecutive bridges of one kind extend a ladder. Every test names
/// a bond between i - 1..=i + 1 and j - 1..=j + 1, so only residues next to a bonding partner of
/// i's neighbourhood can bridge with it: linear, where testing every pair (as mkdssp does) is
/// quadratic.
fn ladders(breaks: &Breaks, bonds: &HydrogenBonds) -> Vec<Ladder> {
    let n = bonds.acceptors.len();
    let bond = |donor: usize, acceptor: usize| bonds.bond(donor, acceptor);
    let mut ladders: Vec<Ladder> = Vec::new();
    let mut candidates = Vec::new();
    for i in 1..n.saturating_sub(4) {
        candidates.clear();
        for k in i - 1..=i + 1 {
            let accepting = bonds.acceptors[k].0.iter().map(|&(a, _)| a).filter(|&a| a != usize::MAX);
            for p in accepting.chain(bonds.donors[k].iter().copied()) {
                candidates.extend((p.saturating_sub(1)..=p + 1).filter(|&j| j >= i + 3 && j + 1 < n));
            }
        }
        candidates.sort_unstable();
        candidates.dedup();
        for &j in &candidates {
            if !(breaks.unbroken(i - 1, i + 1) && breaks.unbroken(j - 1, j + 1)) {
                continue;
            }
            let (a, b, c, d, e, f) = (i - 1, i, i + 1, j - 1, j, j + 1);
            let kind = if (bond(c, e) && bond(e, a)) || (bond(f, b) && bond(b, d)) {
                BridgeKind::Parallel
            } else if (bond(c, d) && bond(f, a)) || (bond(e, b) && bond(b, e)) {
                BridgeKind::Antiparallel
            } else {
                continue;
            };
            let extends = ladders.iter_mut().find(|l| {
                l.kind == kind
                    && i == l.i.last().copied().unwrap_or(usize::MAX).wrapping_add(1)
                    && match kind {
                        BridgeKind::Parallel => l.j.back().is_some_and(|&b| b + 1 == j),
                        BridgeKind::Antiparallel => l.j.front().is_some_and(|&f| f.wrapping_sub(1) == j),
                    }
            });
            match extends {
                Some(ladder) => {
                    ladder.i.push(i);
                    match kind {
                        BridgeKind::Parallel => ladder.j.push_back(j),
                        BridgeKind::Antiparallel => ladder.j.push_front(j),
                    }
                }
                None => ladders.push(Ladder { kind, i: vec![i], j: [j].into() }),
            }
        }
    }
    ladders
}

/// Ladders of one kind joined across a beta bulge: gaps of fewer than 6 residues on one strand
/// and 3 on the other (or fewer than 3 on one alone), on unbroken runs, as mkdssp joins them.
fn join_across_bulges(mut ladders: Vec<Ladder>, breaks: &Breaks) -> Vec<Ladder> {
    ladders.sort_by_key(|l| l.i[0]);
    let ends = |l: &Ladder| (l.i[0], *l.i.last().unwrap(), l.j[0], *l.j.back().unwrap());
    let mut a = 0;
    while a < ladders.len() {
        let mut b = a + 1;
        while b < ladders.len() {
            let (first, second) = (&ladders[a], &ladders[b]);
            let ((ibi, iei, jbi, jei), (ibj, iej, jbj, jej)) = (ends(first), ends(second));
            let joinable = first.kind == second.kind
                && breaks.unbroken(ibi.min(ibj), iei.max(iej))
                && breaks.unbroken(jbi.min(jbj), jei.max(jej))
                && gap(ibj, iei) < 6
                && !(iei >= ibj && ibi <= iej);
            let bulge = joinable
                && match first.kind {
                    BridgeKind::Parallel => (gap(jbj, jei) < 6 && gap(ibj, iei) < 3) || gap(jbj, jei) < 3,
                    BridgeKind::Antiparallel => (gap(jbi, jej) < 6 && gap(ibj, iei) < 3) || gap(jbi, jej) < 3,
                };
            if !bulge {
                b += 1;
                continue;
            }
            let second = ladders.remove(b);
            let first = &mut ladders[a];
            first.i.extend(second.i);
            match first.kind {
                BridgeKind::Parallel => first.j.extend(second.j),
                BridgeKind::Antiparallel => second.j.into_iter().rev().for_each(|j| first.j.push_front(j)),
            }
        }
        a += 1;
    }
    ladders
}

/// E over ladders of more than one bridge, B over lone bridges (E wins where they meet).
fn mark_ladders(ladders: &[Ladder], ss: &mut [SecondaryStructure]) {
    for ladder in ladders {
        let kind = if ladder.i.len() > 1 { SecondaryStructure::Strand } else { SecondaryStructure::Bridge };
        let (i0, i1) = (ladder.i[0], *ladder.i.last().unwrap());
        let (j0, j1) = (ladder.j[0], *ladder.j.back().unwrap());
        for k in (i0..=i1).chain(j0..=j1) {
            if ss[k] != SecondaryStructure::Strand {
                ss[k] = kind;
            }
        }
    }
}

/// Helices where two consecutive n-turns start: alpha (H) first, 3-10 (G) only over coil, pi
/// (I) over coil and alpha, as mkdssp 4 prefers pi.
fn mark_helices(turns: &Turns, ss: &mut [SecondaryStructure]) {
    let n = ss.len();
    for i in 1..n.saturating_sub(4) {
        if turns.starts(4, i) && turns.starts(4, i - 1) {
            ss[i..=i + 3].fill(SecondaryStructure::AlphaHelix);
        }
    }
    for i in 1..n.saturating_sub(3) {
        if turns.starts(3, i)
            && turns.starts(3, i - 1)
            && ss[i..=i + 2].iter().all(|s| matches!(s, SecondaryStructure::Coil | SecondaryStructure::Helix310))
        {
            ss[i..=i + 2].fill(SecondaryStructure::Helix310);
        }
    }
    for i in 1..n.saturating_sub(5) {
        if turns.starts(5, i)
            && turns.starts(5, i - 1)
            && ss[i..=i + 4].iter().all(|s| {
                matches!(s, SecondaryStructure::Coil | SecondaryStructure::PiHelix | SecondaryStructure::AlphaHelix)
            })
        {
            ss[i..=i + 4].fill(SecondaryStructure::PiHelix);
        }
    }
}

/// Over what is left: T inside an n-turn, else S where the CA kappa angle (between CA i-2 -> i
/// and i -> i+2) passes 70 degrees.
fn mark_turns_and_bends(residues: &[Backbone], breaks: &Breaks, turns: &Turns, ss: &mut [SecondaryStructure]) {
    let n = ss.len();
    for i in 1..n.saturating_sub(1) {
        if ss[i] != SecondaryStructure::Coil {
            continue;
        }
        let turn = (3..=5).any(|stride| (1..stride).any(|k| i >= k && turns.starts(stride, i - k)));
        if turn {
            ss[i] = SecondaryStructure::Turn;
        } else if i > 1 && i + 2 < n && breaks.unbroken(i - 2, i + 2) {
            let (u, v) = (residues[i].ca - residues[i - 2].ca, residues[i + 2].ca - residues[i].ca);
            let cosine = u.dot(v) / (u.length() * v.length());
            if cosine.clamp(-1.0, 1.0).acos().to_degrees() > BEND_ANGLE {
                ss[i] = SecondaryStructure::Bend;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_assignment_at_other_positions_is_the_assignment_of_the_moved_structure() {
        let mut structure =
            crate::structure::load_path(std::path::Path::new("tests/data/adk_open.pdb")).unwrap().structure;
        let positions: Vec<glam::Vec3> =
            structure.atoms.iter().map(|a| a.position * if a.residue < 100 { 1.0 } else { 1.03 }).collect();
        let before = super::assign(&structure);
        let at = super::assign_at(&structure, &positions).unwrap();
        for (atom, &p) in structure.atoms.iter_mut().zip(&positions) {
            atom.position = p;
        }
        assert_eq!(at, super::assign(&structure));
        assert!(at != before, "stretching half the protein by 3% breaks some of its hydrogen bonds");
        let error = super::assign_at(&structure, &positions[1..]).unwrap_err();
        assert_eq!(error, "DSSP: 3340 positions for the structure's 3341 atoms");
    }

    use super::*;
    use crate::structure::{Element, ShortName, StructureBuilder};

    fn backbone_at(x: f64) -> Backbone {
        let p = |dx: f64| DVec3::new(x + dx, 0.0, 0.0);
        Backbone { residue: 0, n: p(0.0), ca: p(1.0), c: p(2.0), o: p(3.0), h: None, break_before: false }
    }

    #[test]
    fn the_energy_is_kabsch_and_sanders() {
        // A straight N-H ... O=C: r_ON 2.9, r_CH 3.13, r_OH 1.9, r_CN 4.13 Å.
        let donor = Backbone { h: Some(DVec3::X), ..backbone_at(0.0) };
        let acceptor = Backbone { o: DVec3::new(2.9, 0.0, 0.0), c: DVec3::new(4.13, 0.0, 0.0), ..backbone_at(10.0) };
        let expected = 0.084 * 332.0 * (1.0 / 2.9 + 1.0 / 3.13 - 1.0 / 1.9 - 1.0 / 4.13);
        assert!((energy(&donor, &acceptor).unwrap() - expected).abs() < 1e-3);
        assert!(expected < MAX_HBOND_ENERGY, "a bond: {expected}");
        // Atoms on top of each other clash: the floor, not an infinity.
        let clash = Backbone { o: DVec3::new(1.2, 0.0, 0.0), ..acceptor };
        assert_eq!(energy(&donor, &clash), Some(MIN_HBOND_ENERGY));
        // Proline and chain starts have no amide hydrogen.
        assert_eq!(energy(&backbone_at(0.0), &acceptor), None);
    }

    #[test]
    fn traces_missing_atoms_and_lone_residues_are_coil() {
        let mut b = StructureBuilder::default();
        b.begin_chain("A");
        for k in 0..30 {
            b.begin_residue(ShortName::new("ALA"), k, None);
            let p = glam::Vec3::new(k as f32 * 3.8, 0.0, 0.0);
            b.push_atom(ShortName::new("CA"), Element::C, p, 0.0, false);
        }
        let trace = b.finish(1);
        assert_eq!(assign(&trace), vec![SecondaryStructure::Coil; 30], "a CA-only trace");
        assert!(assign(&Structure::default()).is_empty());
        let mut b = StructureBuilder::default();
        b.begin_residue(ShortName::new("GLY"), 1, None);
        for name in ["N", "CA", "C", "O"] {
            b.push_atom(ShortName::new(name), Element::C, glam::Vec3::ZERO, 0.0, false);
        }
        assert_eq!(assign(&b.finish(1)), [SecondaryStructure::Coil], "one residue, its atoms on one point");
    }
}
