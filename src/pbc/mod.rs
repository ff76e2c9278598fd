//! Molecules whole across the periodic box, as MD people look at them: MDAnalysis's `unwrap`
//! transformation (each molecule made whole, its first atom kept where it is), and for
//! `center:SEL` its `center_in_box` (the selection's centre of geometry moved to the box centre)
//! then `wrap` by molecule (each molecule's centre of mass put into the box, the molecule moved
//! with it by whole box vectors). A molecule is a connected set of bonded atoms, its bonds
//! perceived once under the minimum image; per frame the work is linear in the atoms: one pass
//! over a spanning tree of each molecule, parents before children. Plain Rust.

mod frames;

pub use frames::PeriodicFrames;

use crate::representation::bonds::perceive_in;
use crate::selection::Selection;
use crate::structure::{Structure, UnitCell};
use glam::Vec3;

/// How molecules that cross the periodic box are shown.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum PbcMode {
    /// As the file has them.
    #[default]
    AsRead,
    /// Every molecule whole.
    Whole,
    /// Every molecule whole, the selection centred in the box and the other molecules wrapped
    /// into the box around it.
    Center(Selection),
}

impl std::str::FromStr for PbcMode {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let text = text.trim();
        match text {
            "off" | "none" => Ok(Self::AsRead),
            "whole" => Ok(Self::Whole),
            _ => match text.split_once(':') {
                Some(("center" | "centre", selection)) => {
                    selection.parse().map(Self::Center).map_err(|e| format!("--pbc {text}: {e}"))
                }
                _ => Err(format!("--pbc {text}: expected whole, center:SELECTION (center:protein) or off")),
            },
        }
    }
}

impl std::fmt::Display for PbcMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::AsRead => f.write_str("off"),
            Self::Whole => f.write_str("whole"),
            Self::Center(selection) => write!(f, "center:{selection}"),
        }
    }
}

/// What a mode needs of a structure, worked out once: its molecules, a spanning tree of each,
/// the masses and the atoms to centre.
#[derive(Clone, Debug, PartialEq)]
pub struct Periodic {
    /// The mode it was prepared for.
    pub mode: PbcMode,
    /// `[atom, parent]` for every atom but each molecule's first, parents first (breadth-first
    /// from the molecule's lowest-numbered atom).
    links: Vec<[u32; 2]>,
    /// The atoms of each molecule: `members[starts[m]..starts[m + 1]]`.
    members: Vec<u32>,
    starts: Vec<u32>,
    masses: Vec<f32>,
    /// The atoms whose centre `center:` puts at the box centre.
    centred: Vec<u32>,
    /// The structure's own box, for frames that state none.
    fallback: Option<UnitCell>,
}

/// What the molecule of an atom crossing the box says about a file: the bonds a wrapped
/// molecule has under the minimum image and not in the file's coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Broken {
    /// Bonds longer in the file than under the minimum image (cut by the box).
    pub cut_bonds: usize,
    /// Molecules with such a bond.
    pub molecules: usize,
    /// Of the cut bonds, those in molecules of more than one residue (chains, not waters).
    pub polymer_cut_bonds: usize,
}

impl Periodic {
    /// Prepares `mode` for `structure`: bonds perceived under its box where it has one (else
    /// as they stand: a topology without a box is usually written whole). `None` for
    /// [`PbcMode::AsRead`].
    pub fn new(structure: &Structure, mode: &PbcMode) -> Result<Option<Self>, String> {
        let centred = match mode {
            PbcMode::AsRead => return Ok(None),
            PbcMode::Whole => Vec::new(),
            PbcMode::Center(selection) => {
                let atoms = selection.atoms(structure).map_err(|e| format!("--pbc center:{selection}: {e}"))?;
                atoms.indices().collect()
            }
        };
        let (links, members, starts) = spanning_trees(structure.atoms.len(), &molecular_bonds(structure));
        Ok(Some(Self {
            mode: mode.clone(),
            links,
            members,
            starts,
            masses: structure.atoms.iter().map(|a| a.element.mass()).collect(),
            centred,
            fallback: structure.cell,
        }))
    }

    /// Molecules (connected sets of bonded atoms), ions and waters included.
    pub fn molecule_count(&self) -> usize {
        self.starts.len() - 1
    }

    /// The box used for positions that state `cell` (the structure's own where they state none).
    pub fn cell_for<'a>(&'a self, cell: Option<&'a UnitCell>) -> Option<&'a UnitCell> {
        cell.or(self.fallback.as_ref())
    }

    /// Applies the mode to `positions` (structure order, Å) in the box `cell`. `Err` where
    /// neither the positions nor the structure state a box.
    pub fn apply(&self, positions: &mut [Vec3], cell: Option<&UnitCell>) -> Result<(), String> {
        let cell = self.cell_for(cell).ok_or("no periodic box is stated, so molecules cannot be made whole")?;
        if positions.len() != self.masses.len() {
            return Err(format!("{} positions for {} atoms", positions.len(), self.masses.len()));
        }
        for &[atom, parent] in &self.links {
            let parent = positions[parent as usize];
            let child = &mut positions[atom as usize];
            *child = parent + cell.minimum_image(*child - parent);
        }
        if let PbcMode::Center(_) = self.mode {
            self.centre_and_wrap(positions, cell);
        }
        Ok(())
    }

    /// `center_in_box` (the centred atoms' centre of geometry to the box centre), then `wrap`
    /// with compound fragments (each molecule moved by the lattice translation that puts its
    /// centre of mass, `sum m x / sum m`, into the box).
    fn centre_and_wrap(&self, positions: &mut [Vec3], cell: &UnitCell) {
        if !self.centred.is_empty() {
            let sum: Vec3 = self.centred.iter().map(|&i| positions[i as usize]).sum();
            let shift = cell.centre() - sum / self.centred.len() as f32;
            positions.iter_mut().for_each(|p| *p += shift);
        }
        for molecule in self.starts.windows(2) {
            let atoms = &self.members[molecule[0] as usize..molecule[1] as usize];
            let (weighted, mass) = atoms.iter().fold((Vec3::ZERO, 0.0), |(sum, mass), &i| {
                let m = self.masses[i as usize];
                (sum + m * positions[i as usize], mass + m)
            });
            let centre = if mass > 0.0 {
                weighted / mass
            } else {
                atoms.iter().map(|&i| positions[i as usize]).sum::<Vec3>() / atoms.len() as f32
            };
            let shift = cell.into_box(centre);
            if shift != Vec3::ZERO {
                atoms.iter().for_each(|&i| positions[i as usize] += shift);
            }
        }
    }
}

/// Where `structure`'s molecules cross its box: bonds it has under the minimum image that its
/// coordinates stretch past half the least box height. Zero without a box.
pub fn broken_molecules(structure: &Structure) -> Broken {
    let Some(cell) = &structure.cell else { return Broken::default() };
    let half = cell.heights().into_iter().fold(f32::INFINITY, f32::min) * 0.5;
    let bonds = molecular_bonds(structure);
    let (_, members, starts) = spanning_trees(structure.atoms.len(), &bonds);
    let mut molecule_of = vec![0u32; structure.atoms.len()];
    for (m, range) in starts.windows(2).enumerate() {
        members[range[0] as usize..range[1] as usize].iter().for_each(|&a| molecule_of[a as usize] = m as u32);
    }
    let atom = |i: u32| &structure.atoms[i as usize];
    let cut: Vec<[u32; 2]> =
        bonds.iter().copied().filter(|&[i, j]| atom(i).position.distance(atom(j).position) > half).collect();
    // A molecule of several residues: its first atom's residue is not its last atom's.
    let polymer = |m: u32| {
        let atoms = &members[starts[m as usize] as usize..starts[m as usize + 1] as usize];
        atoms.iter().any(|&a| atom(a).residue != atom(atoms[0]).residue)
    };
    let mut molecules: Vec<u32> = cut.iter().map(|&[i, _]| molecule_of[i as usize]).collect();
    let polymer_cut_bonds = molecules.iter().filter(|&&m| polymer(m)).count();
    molecules.sort_unstable();
    molecules.dedup();
    Broken { cut_bonds: cut.len(), molecules: molecules.len(), polymer_cut_bonds }
}

/// The bonds that hold molecules together: those perceived under the structure's box, and one
/// from each atom no bond reaches in a residue of several atoms (a virtual site, as TIP4P's MW
/// 0.15 Å from its oxygen, closer than any bond) to another atom of its residue, so that it
/// moves with its molecule.
fn molecular_bonds(structure: &Structure) -> Vec<[u32; 2]> {
    let mut bonds = perceive_in(structure, structure.cell.as_ref()).pairs;
    let mut bonded = vec![false; structure.atoms.len()];
    for &[i, j] in &bonds {
        bonded[i as usize] = true;
        bonded[j as usize] = true;
    }
    for residue in structure.residues.iter().filter(|r| r.atoms.len() > 1) {
        let anchor = |atom: u32| if atom == residue.atoms.start { atom + 1 } else { residue.atoms.start };
        bonds.extend(residue.atoms.clone().filter(|&a| !bonded[a as usize]).map(|a| [anchor(a), a]));
    }
    bonds
}

/// A breadth-first spanning tree of each connected set of atoms under `bonds`, from its
/// lowest-numbered atom: the `[atom, parent]` links (parents first), and the atoms of each set
/// as `members[starts[m]..starts[m + 1]]`.
fn spanning_trees(atom_count: usize, bonds: &[[u32; 2]]) -> (Vec<[u32; 2]>, Vec<u32>, Vec<u32>) {
    // Neighbours in compressed rows: atom a's are `neighbours[first[a]..first[a + 1]]`.
    let mut first = vec![0u32; atom_count + 1];
    for &[i, j] in bonds {
        first[i as usize + 1] += 1;
        first[j as usize + 1] += 1;
    }
    for a in 0..atom_count {
        first[a + 1] += first[a];
    }
    let mut fill = first.clone();
    let mut neighbours = vec![0u32; 2 * bonds.len()];
    for &[i, j] in bonds {
        for (from, to) in [(i, j), (j, i)] {
            neighbours[fill[from as usize] as usize] = to;
            fill[from as usize] += 1;
        }
    }
    let mut seen = vec![false; atom_count];
    let (mut links, mut members, mut starts) = (Vec::new(), Vec::with_capacity(atom_count), vec![0u32]);
    for root in 0..atom_count {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut next = members.len();
        members.push(root as u32);
        while next < members.len() {
            let atom = members[next];
            next += 1;
            for &other in &neighbours[first[atom as usize] as usize..first[atom as usize + 1] as usize] {
                if !std::mem::replace(&mut seen[other as usize], true) {
                    members.push(other);
                    links.push([other, atom]);
                }
            }
        }
        starts.push(members.len() as u32);
    }
    (links, members, starts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::{Element, ShortName, StructureBuilder};

    /// Two waters and an ion in a 20 Å cube, the first water wrapped across the x faces.
    fn wrapped_waters() -> Structure {
        let mut b = StructureBuilder::with_capacity(7);
        let water = |b: &mut StructureBuilder, number: i32, o: Vec3, h1: Vec3, h2: Vec3| {
            b.begin_residue(ShortName::new("SOL"), number, None);
            for (name, element, p) in [("OW", Element::O, o), ("HW1", Element::H, h1), ("HW2", Element::H, h2)] {
                b.push_atom(ShortName::new(name), element, p, 0.0, false);
            }
        };
        water(&mut b, 1, Vec3::new(19.8, 5.0, 5.0), Vec3::new(0.6, 5.0, 5.0), Vec3::new(19.5, 5.9, 5.0));
        water(&mut b, 2, Vec3::new(8.0, 8.0, 8.0), Vec3::new(8.96, 8.0, 8.0), Vec3::new(7.7, 8.9, 8.0));
        b.begin_residue(ShortName::new("NA"), 3, None);
        b.push_atom(ShortName::new("NA"), Element::from_symbol("Na").unwrap(), Vec3::new(25.0, -3.0, 4.0), 0.0, false);
        let mut s = b.finish(1);
        s.cell = UnitCell::from_lengths_angles([20.0; 3], [90.0; 3]);
        s
    }

    fn positions(s: &Structure) -> Vec<Vec3> {
        s.atoms.iter().map(|a| a.position).collect()
    }

    #[test]
    fn whole_moves_a_wrapped_hydrogen_back_to_its_oxygen_and_leaves_the_rest() {
        let s = wrapped_waters();
        let periodic = Periodic::new(&s, &PbcMode::Whole).unwrap().unwrap();
        assert_eq!(periodic.molecule_count(), 3);
        let mut p = positions(&s);
        periodic.apply(&mut p, None).unwrap();
        assert!((p[1] - Vec3::new(20.6, 5.0, 5.0)).length() < 1e-4, "{}", p[1]);
        assert_eq!(&p[2..], &positions(&s)[2..], "only the cut bond's atom moves");
        assert_eq!(broken_molecules(&s), Broken { cut_bonds: 1, molecules: 1, polymer_cut_bonds: 0 });
        let mut whole = s.clone();
        whole.atoms.iter_mut().zip(&p).for_each(|(a, &q)| a.position = q);
        assert_eq!(broken_molecules(&whole), Broken::default());
    }

    #[test]
    fn center_puts_the_selection_at_the_box_centre_and_wraps_the_others_by_their_centre_of_mass() {
        let s = wrapped_waters();
        let mode: PbcMode = "center:resid 2".parse().unwrap();
        let periodic = Periodic::new(&s, &mode).unwrap().unwrap();
        let mut p = positions(&s);
        periodic.apply(&mut p, None).unwrap();
        let centre = (p[3] + p[4] + p[5]) / 3.0;
        assert!((centre - Vec3::splat(10.0)).length() < 1e-4, "{centre}");
        let cell = s.cell.unwrap();
        for molecule in [0..3, 6..7] {
            let f = cell.fractional(p[molecule.start]);
            assert!(f.cmpge(Vec3::splat(-0.1)).all() && f.cmple(Vec3::splat(1.1)).all(), "{molecule:?}: {f}");
        }
        // The first water stays whole through the wrap.
        assert!((p[0].distance(p[1]) - 0.8).abs() < 1e-3);
    }

    #[test]
    fn modes_parse_and_a_missing_box_is_an_error() {
        assert_eq!("whole".parse::<PbcMode>(), Ok(PbcMode::Whole));
        assert_eq!("off".parse::<PbcMode>(), Ok(PbcMode::AsRead));
        assert_eq!("center:protein".parse::<PbcMode>().unwrap().to_string(), "center:protein");
        assert!("center:(".parse::<PbcMode>().is_err());
        assert!("wrap".parse::<PbcMode>().unwrap_err().contains("expected whole"));
        let mut s = wrapped_waters();
        s.cell = None;
        let periodic = Periodic::new(&s, &PbcMode::Whole).unwrap().unwrap();
        let error = periodic.apply(&mut positions(&s), None).unwrap_err();
        assert!(error.contains("no periodic box"), "{error}");
        assert!(Periodic::new(&s, &"center:resname XYZ".parse().unwrap()).is_err());
    }
}
