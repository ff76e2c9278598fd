"""Writes tests/data/writers/ from the files in tests/data with the writers MD and PDB users
have: gemmi (PDB with hybrid-36 numbers, mmCIF) and mdtraj (PDB with numbers wrapped modulo
100,000 and 10,000). Run from the repository root: `pip install gemmi mdtraj` and
`python3 tests/data/writers/make.py`. The outputs are committed; this script is how they
were made."""

import gzip
import io
import os
import gemmi
import mdtraj
import numpy as np

DATA = "tests/data"
OUT = "tests/data/writers"


def gz_write(path, text):
    with gzip.GzipFile(path, "wb", compresslevel=9, mtime=0) as f:
        f.write(text.encode())


def water_box(waters=44101):
    """A 132,303-atom water box: the solvent of adk_oplsaa.pdb (O and both H of each TIP4P
    water, without the virtual site), tiled along x until there are `waters` molecules."""
    # Read by columns here: gemmi merges the file's wrapped residue numbers.
    src = []
    for line in open(f"{DATA}/adk_oplsaa.pdb"):
        if line.startswith("ATOM") and line[17:20] == "SOL":
            name = line[12:16].strip()
            if name == "OW":
                src.append([])
            xyz = [float(line[30 + 8 * k:38 + 8 * k]) for k in range(3)]
            src[-1].append((name, xyz))
    box = gemmi.Structure()
    box.cell = gemmi.UnitCell(240.0, 80.0, 80.0, 90, 90, 90)
    model = gemmi.Model(1)
    chain = gemmi.Chain("W")
    n = 0
    tile = 0
    while n < waters:
        for r in src:
            if n == waters:
                break
            res = gemmi.Residue()
            res.name = "HOH"
            res.seqid = gemmi.SeqId(n + 1, " ")
            res.het_flag = "H"
            for name, (x, y, z) in r:
                if name == "MW":
                    continue
                atom = gemmi.Atom()
                atom.name = name
                atom.element = gemmi.Element("O" if name == "OW" else "H")
                atom.pos = gemmi.Position(x + 80.0 * tile, y, z)
                atom.occ = 1.0
                res.add_atom(atom)
            chain.add_residue(res)
            n += 1
        tile += 1
    model.add_chain(chain)
    box.add_model(model)
    box.setup_entities()
    return box


box = water_box()
assert box[0].count_atom_sites() == 132303
gz_write(f"{OUT}/water_box_gemmi.pdb.gz", box.make_pdb_string())
doc = box.make_mmcif_document()
gz_write(f"{OUT}/water_box_gemmi.cif.gz", doc.as_string())

# mdtraj writes serials modulo 100,000 and residue numbers modulo 10,000.
tmp = "/tmp/molfocus_box.pdb"
with open(tmp, "w") as f:
    f.write(box.make_pdb_string())
traj = mdtraj.load(tmp)
traj.save_pdb(tmp)
with open(tmp) as f:
    gz_write(f"{OUT}/water_box_mdtraj.pdb.gz", f.read())
os.remove(tmp)

# The solvated protein as gemmi writes it, in both formats.
adk = gemmi.read_structure(f"{DATA}/adk_oplsaa.pdb")
adk.setup_entities()
gz_write(f"{OUT}/adk_oplsaa_gemmi.cif.gz", adk.make_mmcif_document().as_string())

# A cryo-EM entry's PDB header: a unit cell of 1 A and a blank Z field (as in PDB 6MSM).
open_state = gemmi.read_structure(f"{DATA}/adk_open.pdb")
text = open_state.make_pdb_string()
lines = [l for l in text.splitlines() if not l.startswith("CRYST1")]
cryst = "CRYST1    1.000    1.000    1.000  90.00  90.00  90.00 P 1"
with open(f"{OUT}/cryo_em_cell.pdb", "w") as f:
    f.write("\n".join([cryst] + lines[:400]) + "\n")

# mdtraj's own PDB of adk_open (CRYST1, MODEL, element column, CONECT-free protein).
t = mdtraj.load(f"{DATA}/adk_open.pdb")
t.save_pdb(f"{OUT}/adk_open_mdtraj.pdb")

# The first five frames of adk_dims.dcd as mdtraj writes an XTC (nm, GROMACS precision): a
# trajectory centred away from its topology's coordinates, as CHARMM-GUI and NAMD leave them.
dims = mdtraj.load(f"{DATA}/adk_dims.dcd", top=f"{DATA}/adk_open.pdb")[:5]
dims.save_xtc(f"{OUT}/adk_dims_mdtraj.xtc")
