//! Bonds between atoms, found once per structure: those the file states (PDB `CONECT`) and
//! those perceived from distances by Jmol's rule: atoms i and j are bonded when
//! 0.4 Å < |x_i - x_j| < R_i + R_j + 0.45 Å, R the Cordero et al. (2008) covalent radius,
//! and never two hydrogens. Two more rules keep MD systems as their users expect them: a
//! monatomic ion (a residue of one metal or halogen atom: Na+, Cl-, Zn2+) bonds by distance to
//! nothing, so an ion in a water box is not drawn bonded to the waters around it; and atoms
//! heaped closer than real matter packs (a broken file) cost bounded work. Linear time: the
//! neighbours come from a grid, the atoms split over the machine's threads. Plain Rust.

use crate::spatial::Grid;
use crate::structure::{Element, Structure, UnitCell};
use glam::{Vec3, Vec4};
use std::ops::ControlFlow;

/// Added to the two covalent radii: Jmol's bond tolerance, Å.
pub const BOND_TOLERANCE_ANGSTROM: f32 = 0.45;
/// Atoms closer than this are not bonded (a clash or an alternate location), Å.
pub const MIN_BOND_ANGSTROM: f32 = 0.4;

/// The most neighbours an atom's search looks at. Real structures need a few dozen (the densest
/// of our test files: 41); past this the atom is in a heap no molecule makes, and the rest of
/// the heap is left unbonded so that the search stays linear in the atoms.
const MAX_CANDIDATES: usize = 512;

/// A structure's bonds: pairs of atom indices, the lower first, sorted, each once (8 bytes a
/// bond).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Bonds {
    /// The pairs.
    pub pairs: Vec<[u32; 2]>,
    /// Atoms whose search stopped at [`MAX_CANDIDATES`] (0 in any real structure).
    pub crowded_atoms: usize,
}

impl Bonds {
    /// What the loader should tell the user about these bonds, if anything.
    pub fn warning(&self) -> Option<String> {
        (self.crowded_atoms > 0).then(|| {
            format!(
                "{} atoms lie heaped closer than molecules pack; some of their bonds are left out",
                self.crowded_atoms
            )
        })
    }
}

/// Elements that bond covalently when alone in a residue; any other lone atom is an ion.
fn forms_covalent_bonds(element: Element) -> bool {
    matches!(element.symbol(), "X" | "H" | "B" | "C" | "N" | "O" | "Si" | "P" | "S" | "Se")
}

/// The structure's bonds: its stated ones and those its distances imply.
pub fn perceive(structure: &Structure) -> Bonds {
    perceive_in(structure, None)
}

/// [`perceive`] in a periodic box: distances are minimum-image ones, so that the bonds of a
/// molecule the simulation wrote across the box's faces are found too. Each atom is searched
/// for at its place in the box and, where it lies within a bond's length of faces, at the
/// images of that place across them.
pub fn perceive_in(structure: &Structure, cell: Option<&UnitCell>) -> Bonds {
    let atoms = &structure.atoms;
    let lone = |a: &crate::structure::Atom| structure.residue_of(a).atoms.len() == 1;
    // Ions are left out of the grid (a non-finite sphere is); the radius is each atom's
    // covalent radius.
    let spheres: Vec<Vec4> = atoms
        .iter()
        .map(|a| {
            if lone(a) && !forms_covalent_bonds(a.element) {
                Vec4::NAN
            } else {
                let p = cell.map_or(a.position, |cell| a.position + cell.into_box(a.position));
                p.extend(a.element.covalent_radius_angstrom())
            }
        })
        .collect();
    let r_max = spheres.iter().filter(|s| s.is_finite()).map(|s| s.w).fold(0.0f32, f32::max);
    let longest_bond = 2.0 * r_max + BOND_TOLERANCE_ANGSTROM;
    let grid = Grid::new(&spheres, longest_bond);
    let min2 = MIN_BOND_ANGSTROM * MIN_BOND_ANGSTROM;
    // The atoms a thread searches from, in the grid's order (neighbours' searches read the same
    // memory); its pairs and crowded atoms.
    let search = |slots: std::ops::Range<usize>| {
        let (mut pairs, mut crowded) = (Vec::new(), 0);
        let mut images = [Vec3::ZERO; 27];
        for (&sphere, &i) in grid.spheres[slots.clone()].iter().zip(&grid.indices[slots]) {
            let hydrogen = atoms[i as usize].element == Element::H;
            let mut seen = 0;
            let image_count =
                cell.map_or(1, |cell| images_near_faces(cell, sphere.truncate(), longest_bond, &mut images));
            for offset in &images[..image_count] {
                let p = sphere.truncate() + *offset;
                grid.near(p, sphere.w + r_max + BOND_TOLERANCE_ANGSTROM, |run, first| {
                    for (other, &j) in run.iter().zip(&grid.indices[first..]) {
                        let reach = sphere.w + other.w + BOND_TOLERANCE_ANGSTROM;
                        let d2 = p.distance_squared(other.truncate());
                        // Each pair once, from its lower index.
                        if j > i
                            && d2 > min2
                            && d2 < reach * reach
                            && !(hydrogen && atoms[j as usize].element == Element::H)
                        {
                            pairs.push([i, j]);
                        }
                    }
                    seen += run.len();
                    if seen >= MAX_CANDIDATES {
                        return ControlFlow::Break(());
                    }
                    ControlFlow::Continue(())
                });
            }
            crowded += (seen >= MAX_CANDIDATES) as usize;
        }
        (pairs, crowded)
    };
    let n = grid.spheres.len();
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(n.div_ceil(8192)).max(1);
    let chunk = n.div_ceil(threads).max(1);
    let parts: Vec<(Vec<[u32; 2]>, usize)> = if threads == 1 {
        vec![search(0..n)]
    } else {
        std::thread::scope(|scope| {
            let search = &search;
            let workers: Vec<_> = (0..threads)
                .map(|t| scope.spawn(move || search((t * chunk).min(n)..((t + 1) * chunk).min(n))))
                .collect();
            workers.into_iter().map(|w| w.join().expect("a bond search does not panic")).collect()
        })
    };
    let mut pairs = structure.bonds.clone();
    let mut crowded_atoms = 0;
    for (part, crowded) in parts {
        pairs.extend(part);
        crowded_atoms += crowded;
    }
    pairs.sort_unstable();
    pairs.dedup();
    Bonds { pairs, crowded_atoms }
}

/// The places to search from for an atom at `p` (in the box) in a periodic `cell`: `p` itself
/// (offset zero, first) and its images across each face closer than `reach` (the distance to
/// the faces `a` crosses is `f.x` times that height, `f` the box coordinates). Writes the offsets
/// into `out` and returns how many.
fn images_near_faces(cell: &UnitCell, p: Vec3, reach: f32, out: &mut [Vec3; 27]) -> usize {
    let f = cell.fractional(p);
    let heights = cell.heights();
    let steps = |k: usize| {
        let near_low = f[k] * heights[k] < reach;
        let near_high = (1.0 - f[k]) * heights[k] < reach;
        [Some(0.0), near_low.then_some(1.0), near_high.then_some(-1.0)]
    };
    let mut count = 0;
    for x in steps(0).into_iter().flatten() {
        for y in steps(1).into_iter().flatten() {
            for z in steps(2).into_iter().flatten() {
                out[count] = cell.translation(Vec3::new(x, y, z));
                count += 1;
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::{ShortName, StructureBuilder};
    use glam::Vec3;

    /// A structure of one residue per group of `(name, element, x, y, z)` atoms.
    fn molecule(residues: &[(&str, &[(&str, &str, [f32; 3])])]) -> Structure {
        let mut b = StructureBuilder::with_capacity(16);
        b.begin_chain_in_segment("A", "");
        for (k, (name, atoms)) in residues.iter().enumerate() {
            b.begin_residue(ShortName::new(name), k as i32 + 1, None);
            for (atom, element, xyz) in atoms.iter() {
                b.push_atom(ShortName::new(atom), Element::from_symbol(element).unwrap(), Vec3::from(*xyz), 0.0, false);
            }
        }
        b.finish(1)
    }

    fn names(s: &Structure, bonds: &Bonds) -> Vec<String> {
        bonds
            .pairs
            .iter()
            .map(|&[a, b]| format!("{}-{}", s.atoms[a as usize].name.as_str(), s.atoms[b as usize].name.as_str()))
            .collect()
    }

    #[test]
    fn a_water_has_two_bonds_and_no_h_h_bond() {
        // TIP3P: O-H 0.9572 Å, H-O-H 104.52°.
        let s = molecule(&[(
            "HOH",
            &[("O", "O", [0.0, 0.0, 0.0]), ("H1", "H", [0.9572, 0.0, 0.0]), ("H2", "H", [-0.2399, 0.9266, 0.0])],
        )]);
        assert_eq!(names(&s, &perceive(&s)), ["O-H1", "O-H2"]);
        // Two hydrogens 0.74 Å apart (H2's bond length) are still not bonded.
        let h2 = molecule(&[("HH", &[("H1", "H", [0.0, 0.0, 0.0]), ("H2", "H", [0.74, 0.0, 0.0])])]);
        assert!(perceive(&h2).pairs.is_empty());
    }

    /// Alanine dipeptide (ACE-ALA-NME) with its hydrogens, in the AMBER tleap geometry of the
    /// widely used test structure (C-H 1.09, N-H 1.01, C=O 1.23, C-N 1.335 Å): 22 atoms and
    /// the 21 bonds of its chemical graph, checked by hand; its nearest non-bonded pairs (1-3
    /// across an angle, about 2.1-2.5 Å) lie beyond their reach.
    #[test]
    #[expect(clippy::approx_constant, reason = "HB3's y coordinate is 3.141 Å, not pi")]
    fn alanine_dipeptide_has_its_21_bonds() {
        let s = molecule(&[
            (
                "ACE",
                &[
                    ("HH31", "H", [2.000, 1.000, -0.000]),
                    ("CH3", "C", [2.000, 2.090, 0.000]),
                    ("HH32", "H", [1.486, 2.454, 0.890]),
                    ("HH33", "H", [1.486, 2.454, -0.890]),
                    ("C", "C", [3.427, 2.641, -0.000]),
                    ("O", "O", [4.391, 1.877, -0.000]),
                ],
            ),
            (
                "ALA",
                &[
                    ("N", "N", [3.555, 3.970, -0.000]),
                    ("H", "H", [2.733, 4.556, -0.000]),
                    ("CA", "C", [4.853, 4.614, -0.000]),
                    ("HA", "H", [5.408, 4.316, 0.890]),
                    ("CB", "C", [5.661, 4.221, -1.232]),
                    ("HB1", "H", [5.123, 4.521, -2.131]),
                    ("HB2", "H", [6.630, 4.719, -1.206]),
                    ("HB3", "H", [5.809, 3.141, -1.241]),
                    ("C", "C", [4.713, 6.129, 0.000]),
                    ("O", "O", [3.601, 6.653, 0.000]),
                ],
            ),
            (
                "NME",
                &[
                    ("N", "N", [5.846, 6.835, 0.000]),
                    ("H", "H", [6.737, 6.359, -0.000]),
                    ("CH3", "C", [5.846, 8.284, 0.000]),
                    ("HH31", "H", [4.819, 8.648, 0.000]),
                    ("HH32", "H", [6.360, 8.648, 0.890]),
                    ("HH33", "H", [6.360, 8.648, -0.890]),
                ],
            ),
        ]);
        let bonds = perceive(&s);
        let expected = [
            "HH31-CH3", "CH3-HH32", "CH3-HH33", "CH3-C", "C-O", "C-N", "N-H", "N-CA", "CA-HA", "CA-CB", "CA-C",
            "CB-HB1", "CB-HB2", "CB-HB3", "C-O", "C-N", "N-H", "N-CH3", "CH3-HH31", "CH3-HH32", "CH3-HH33",
        ];
        let mut got = names(&s, &bonds);
        let mut want: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
        got.sort();
        want.sort();
        assert_eq!(got, want);
        assert_eq!(bonds.crowded_atoms, 0);
    }

    /// Two cysteines of a disulfide as 1hvr-like data place them: SG-SG 2.04 Å (bonded, within
    /// 1.05 + 1.05 + 0.45 = 2.55) and the side chains 3.8 Å apart elsewhere (not bonded).
    #[test]
    fn a_disulfide_bridge_is_perceived() {
        let s = molecule(&[
            ("CYS", &[("CA", "C", [0.0, 0.0, 0.0]), ("CB", "C", [1.53, 0.0, 0.0]), ("SG", "S", [2.15, 1.66, 0.0])]),
            ("CYS", &[("SG", "S", [4.19, 1.66, 0.0]), ("CB", "C", [4.81, 3.32, 0.0]), ("CA", "C", [6.34, 3.32, 0.0])]),
        ]);
        let bonds = perceive(&s);
        assert_eq!(names(&s, &bonds), ["CA-CB", "CB-SG", "SG-SG", "SG-CB", "CB-CA"]);
    }

    #[test]
    fn bonds_cut_by_a_periodic_box_are_found_under_the_minimum_image() {
        // A water cut by every face of a triclinic box, its hydrogens at the far corners'
        // images; a second water far from any face.
        let cell = UnitCell::from_lengths_angles([30.0, 30.0, 30.0], [60.0, 60.0, 90.0]).unwrap();
        let [a, b, c] = cell.vectors;
        let o = Vec3::new(0.1, 0.2, 0.1);
        let h1 = o + Vec3::new(0.9572, 0.0, 0.0) + a + b + c;
        let h2 = o + Vec3::new(-0.2399, -0.9266, 0.0) + b;
        let mut s = molecule(&[
            ("HOH", &[("O", "O", o.into()), ("H1", "H", h1.into()), ("H2", "H", h2.into())]),
            (
                "HOH",
                &[("O", "O", [10.0, 10.0, 10.0]), ("H1", "H", [10.9572, 10.0, 10.0]), ("H2", "H", [10.0, 10.96, 10.0])],
            ),
        ]);
        assert_eq!(names(&s, &perceive(&s)), ["O-H1", "O-H2"], "without the box, only the whole water");
        s.cell = Some(cell);
        assert_eq!(names(&s, &perceive_in(&s, s.cell.as_ref())), ["O-H1", "O-H2", "O-H1", "O-H2"]);
    }

    #[test]
    fn stated_bonds_are_kept_and_ions_bond_only_by_statement() {
        let mut s = molecule(&[
            (
                "HOH",
                &[("O", "O", [0.0, 0.0, 0.0]), ("H1", "H", [0.9572, 0.0, 0.0]), ("H2", "H", [-0.2399, 0.9266, 0.0])],
            ),
            ("NA", &[("NA", "Na", [0.0, 0.0, 2.4])]),
            ("CL", &[("CL", "Cl", [0.0, 3.0, 2.4])]),
            ("LIG", &[("C1", "C", [20.0, 0.0, 0.0]), ("C2", "C", [25.0, 0.0, 0.0])]),
        ]);
        // A CONECT between far atoms stays (the file says so); Na-O at 2.4 Å is an ion's contact.
        s.bonds = vec![[5, 6]];
        assert_eq!(names(&s, &perceive(&s)), ["O-H1", "O-H2", "C1-C2"]);
    }

    #[test]
    fn a_heap_of_atoms_costs_bounded_work_and_says_so() {
        // 20,000 carbons in a 6 Å cube: every search stops at its budget.
        let atoms: Vec<(String, [f32; 3])> = (0..20_000)
            .map(|i| {
                let f = i as f32;
                (format!("C{}", i % 100), [(f * 0.37).sin() * 3.0, (f * 0.71).cos() * 3.0, (f * 0.13).sin() * 3.0])
            })
            .collect();
        let mut b = StructureBuilder::with_capacity(atoms.len());
        b.begin_chain_in_segment("A", "");
        b.begin_residue(ShortName::new("HEAP"), 1, None);
        for (name, xyz) in &atoms {
            b.push_atom(ShortName::new(name), Element::C, Vec3::from(*xyz), 0.0, false);
        }
        let s = b.finish(1);
        let bonds = perceive(&s);
        assert!(bonds.crowded_atoms > 19_000, "{}", bonds.crowded_atoms);
        assert!(bonds.warning().is_some());
        assert!(bonds.pairs.len() <= 20_000 * MAX_CANDIDATES / 2);
    }
}
