"""Writes mdanalysis.json: what MDAnalysis's select_atoms selects for VMD selections, each
translated to MDAnalysis's words: its `around` leaves out its argument where VMD's `within`
keeps it (and, like `within`, takes everything to its right); its ranges are `10:20`; `prop`
before a numeric comparison; `byres` for `same residue as`; `id` for `serial`, `resindex` for
`residue`, `tempfactor` for `beta`; no periodic images, as VMD's `within` has none. Indices
are 0-based, in file order, as runs [first, last]. Run from this folder: python3 make.py
(MDAnalysis 2.x)."""

import json
import warnings

import MDAnalysis as mda

warnings.filterwarnings("ignore")

COMMON = [
    ("all", "all"),
    ("protein", "protein"),
    ("backbone", "backbone"),
    ("not protein", "not protein"),
    ("name CA", "name CA"),
    ("name CA CB", "name CA CB"),
    ("name C*", "name C*"),
    ("name \"C.*\"", "name C*"),
    ("name H?1", "name H?1"),
    ("resname LYS ARG", "resname LYS ARG"),
    ("protein and resid 10 to 20", "protein and resid 10:20"),
    ("protein and resid 5:9 30", "protein and resid 5:9 30"),
    ("residue 0 to 9", "resindex 0:9"),
    ("index 0 to 99 200", "index 0:99 200"),
    ("index > 3000", "index 3001:1000000"),
    ("name CA and resid 1 to 50 or name CB", "name CA and resid 1:50 or name CB"),
    ("not (name N or name C) and resid 5", "not (name N or name C) and resid 5"),
    ("not name N C O and protein", "not name N C O and protein"),
    ("within 5 of resid 42", "(around 5 resid 42) or resid 42"),
    ("exwithin 3.5 of resname LYS", "around 3.5 resname LYS"),
    ("same residue as within 5 of resid 42", "byres ((around 5 resid 42) or resid 42)"),
    ("protein and within 3 of resid 100 to 102", "protein and ((around 3 resid 100:102) or resid 100:102)"),
    ("x > 10", "prop x > 10"),
    ("z <= 0 and name CA", "prop z <= 0 and name CA"),
    ("y < -5 or y >= 20", "prop y < -5 or prop y >= 20"),
    ("same residue as x > 20", "byres prop x > 20"),
]

def with_sme(translated):
    return translated.replace("protein", "(protein or resname SME)").replace(
        "backbone", "(backbone or (resname SME and name N CA C O))"
    )


FILES = {
    "adk_open.pdb": COMMON
    + [
        ("serial 1 to 10", "id 1:10"),
        ("beta > 30", "prop tempfactor > 30"),
        ("beta 0", "prop tempfactor == 0"),
        ("occupancy < 1", "prop occupancy < 1"),
        ("segid 4AKE and name CA", "segid 4AKE and name CA"),
        ("water", "water"),
        ("nucleic", "nucleic"),
    ],
    "adk_oplsaa.gro": COMMON
    + [
        ("water", "water"),
        ("not water and not protein", "not water and not protein"),
        ("resname NA+", "resname NA+"),
        ("water and same residue as (within 5 of protein)", "water and byres (around 5 protein)"),
        ("exwithin 3 of resname NA+", "around 3 resname NA+"),
        ("name OW and within 4 of protein and not water", "name OW and (around 4 (protein and not water))"),
    ],
    # SME (methionine sulfoxide, HETATM) has a protein backbone: VMD's rule counts it,
    # MDAnalysis's name list does not; the translation names it.
    "nmr_neopetrosiamide.pdb": [
        (vmd, with_sme(translated)) for vmd, translated in COMMON
    ]
    + [
        ("element H", "element H"),
        ("hydrogen", "element H"),
        ("noh and backbone", with_sme("not element H and backbone")),
        ("element N O", "element N O"),
        ("chain A and resname SME", "chainID A and resname SME"),
        ("mass > 15", "prop mass > 15"),
        ("mass < 2", "prop mass < 2"),
        ("same chain as index 0", "same chainID as index 0"),
    ],
}


def runs(indices):
    out = []
    for i in indices:
        if out and out[-1][1] == i - 1:
            out[-1][1] = i
        else:
            out.append([i, i])
    return out


cases = []
for name, expressions in FILES.items():
    universe = mda.Universe(f"../{name}")
    for vmd, translated in expressions:
        atoms = universe.select_atoms(translated, periodic=False)
        cases.append(
            {
                "file": name,
                "molfocus": vmd,
                "mdanalysis": translated,
                "count": len(atoms),
                "runs": runs([int(i) for i in atoms.indices]),
            }
        )
with open("mdanalysis.json", "w") as out:
    json.dump({"generator": f"MDAnalysis {mda.__version__}", "cases": cases}, out, indent=0)
print(len(cases), "cases")
