"""Opens every compressed structure file of MDAnalysisTests with molfocus and with MDAnalysis
and prints both atom counts: the check behind the README's list of compressed formats.

    pip install MDAnalysis && pip download MDAnalysisTests==2.11.0 --no-deps -d /tmp/mdat
    tar xzf /tmp/mdat/mdanalysistests-2.11.0.tar.gz -C /tmp/mdat
    python3 tests/data/compressed/mdanalysistests.py /tmp/mdat/mdanalysistests-2.11.0 target/release/molfocus

molfocus keeps the first alternate location of each residue; where a file has others, the
count MDAnalysis gives less those atoms is the one compared (the `altloc` column).
"""

import json
import pathlib
import subprocess
import sys
import warnings

import MDAnalysis as mda

warnings.filterwarnings("ignore")
root, binary = pathlib.Path(sys.argv[1]), sys.argv[2]
structures = (".pdb", ".ent", ".gro", ".cif", ".mmcif", ".pdbx")
compressed = (".gz", ".bz2", ".xz", ".zst")
files = sorted(
    p for p in root.rglob("*")
    if p.suffix in compressed and pathlib.Path(p.stem).suffix.lower() in structures
)
agree = 0
print(f"{'file':<44} {'MDAnalysis':>10} {'altlocs':>8} {'molfocus':>9}  outcome")
for path in files:
    try:
        universe = mda.Universe(str(path))
        theirs = len(universe.atoms)
        # molfocus keeps the first alternate location (blank or the first letter) of each atom.
        alt = getattr(universe.atoms, "altLocs", None)
        skipped = 0
        if alt is not None:
            firsts = {}
            for atom, a in zip(universe.atoms, alt):
                if a:
                    key = (atom.segid, atom.resid, atom.resname)
                    firsts.setdefault(key, a)
                    skipped += a != firsts[key]
    except Exception as e:  # MDAnalysis cannot open it either
        theirs, skipped = None, 0
        their_error = type(e).__name__
    run = subprocess.run([binary, "info", str(path), "--json"], capture_output=True, text=True)
    ours = json.loads(run.stdout)["atoms"] if run.returncode == 0 else None
    if theirs is None:
        outcome = f"MDAnalysis: {their_error}; molfocus: " + ("read" if ours else run.stderr.strip()[:60])
        agree += ours is None
    elif ours == theirs - skipped:
        outcome = "same"
        agree += 1
    else:
        outcome = "DIFFERENT " + run.stderr.strip()[:60]
    name = str(path.relative_to(root / "MDAnalysisTests" / "data"))
    print(f"{name:<44} {theirs if theirs is not None else '-':>10} {skipped:>8} {ours if ours is not None else '-':>9}  {outcome}")
print(f"{agree} of {len(files)} agree")
