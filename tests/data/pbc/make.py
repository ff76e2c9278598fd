"""Writes tests/data/pbc/ with MDAnalysis: molecules made whole across the periodic box, and
the boxes MDAnalysis reads, for molfocus's --pbc to be checked against. Run from the
repository root: `pip install MDAnalysis`, `pip download MDAnalysisTests==2.11.0 --no-deps`,
unpack it, and `python3 tests/data/pbc/make.py PATH/TO/MDAnalysisTests/data`. The outputs are
committed; this script is how they were made (MDAnalysis 2.11).

- adk_oplsaa_{whole,center}.gro.xz: tests/data/adk_oplsaa.gro (adenylate kinase in water, in
  GROMACS's rhombic dodecahedron, the protein cut by the box) after `unwrap`, and after
  `unwrap`, `center_in_box(protein)` and `wrap(compound="fragments")`;
- adk_oplsaa_xtc5_whole.gro.xz, adk_oplsaa_xtc10_center.gro.xz: frames 5 and 10 (from 1) of
  tests/data/adk_oplsaa.xtc, the same ways;
- tip125.pdb, tip125.dcd: MDAnalysisTests' 125 TIP3P waters in a triclinic box (CHARMM 36,
  gamma 44 degrees), every atom wrapped into the box (`wrap`, compound atoms, so that waters at
  the faces are cut) and written as a DCD with a unit cell per frame, the topology as a PDB
  (CRYST1) of frame 1; tip125_whole_f7.pdb: frame 7 of that after `unwrap` (by the PSF's bonds);
- cells.json: the box of each input as MDAnalysis reads it (a, b, c in Å, alpha, beta, gamma
  in degrees).

Bonds of adk_oplsaa are MDAnalysis's guess (vdW radii, fudge 0.55) under the box: the GRO
states none (TIP4P's virtual site is given radius 0, which bonds it to its oxygen).
"""

import json
import lzma
import os
import sys
import tempfile
import warnings

import MDAnalysis as mda
import MDAnalysis.transformations as trans
from MDAnalysis.guesser import DefaultGuesser

warnings.filterwarnings("ignore")
DATA = "tests/data"
OUT = "tests/data/pbc"


def with_bonds(u):
    # TIP4P's virtual site (MW, typed DUMMY) has no radius: radius 0 bonds it to its oxygen.
    guesser = DefaultGuesser(u, box=u.dimensions, vdwradii={"DUMMY": 0.0})
    bonds = guesser.guess_bonds(u.atoms, u.atoms.positions)
    u.add_TopologyAttr("bonds", bonds)
    return u


def write_xz(atoms, name):
    with tempfile.TemporaryDirectory() as tmp:
        plain = os.path.join(tmp, name.removesuffix(".xz"))
        atoms.write(plain)
        with open(plain, "rb") as f, lzma.open(os.path.join(OUT, name), "wb", preset=9) as out:
            out.write(f.read())


def made_whole(u, center):
    steps = [trans.unwrap(u.atoms)]
    if center:
        protein = u.select_atoms("protein")
        steps += [trans.center_in_box(protein), trans.wrap(u.atoms, compound="fragments")]
    u.trajectory.add_transformations(*steps)
    return u


def cell(dimensions):
    return [round(float(x), 4) for x in dimensions]


def main(mdanalysis_tests):
    cells = {}
    gro = f"{DATA}/adk_oplsaa.gro"
    for center, name in [(False, "adk_oplsaa_whole.gro.xz"), (True, "adk_oplsaa_center.gro.xz")]:
        u = made_whole(with_bonds(mda.Universe(gro)), center)
        write_xz(u.atoms, name)
    cells["adk_oplsaa.gro"] = cell(mda.Universe(gro).dimensions)
    cells["adk_oplsaa.pdb"] = cell(mda.Universe(f"{DATA}/adk_oplsaa.pdb").dimensions)
    xtc = f"{DATA}/adk_oplsaa.xtc"
    for frame, center, name in [(5, False, "adk_oplsaa_xtc5_whole.gro.xz"), (10, True, "adk_oplsaa_xtc10_center.gro.xz")]:
        u = with_bonds(mda.Universe(gro))
        u.load_new(xtc)
        u = made_whole(u, center)
        u.trajectory[frame - 1]
        write_xz(u.atoms, name)
    u = mda.Universe(gro, xtc)
    cells["adk_oplsaa.xtc"] = cell(u.trajectory[0].dimensions)

    psf, dcd = (os.path.join(mdanalysis_tests, f"tip125_tric_C36.{e}") for e in ("psf", "dcd"))
    u = mda.Universe(psf, dcd)
    u.trajectory.add_transformations(trans.wrap(u.atoms, compound="atoms"))
    with mda.Writer(f"{OUT}/tip125.dcd", u.atoms.n_atoms) as w:
        for _ in u.trajectory:
            w.write(u.atoms)
    u.trajectory[0]
    u.atoms.write(f"{OUT}/tip125.pdb")
    cells["tip125.pdb"] = cell(mda.Universe(f"{OUT}/tip125.pdb").dimensions)
    # The PSF states the bonds.
    u = mda.Universe(psf, f"{OUT}/tip125.dcd")
    cells["tip125.dcd"] = cell(u.trajectory[0].dimensions)
    u.trajectory.add_transformations(trans.unwrap(u.atoms))
    u.trajectory[6]
    u.atoms.write(f"{OUT}/tip125_whole_f7.pdb")
    with open(f"{OUT}/cells.json", "w") as f:
        json.dump(cells, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1])
