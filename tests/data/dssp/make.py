"""Writes mkdssp.json: mkdssp's 8-state assignment of every residue of the chains in this
folder (the PDB chains of MDAnalysisTests' data/dssp, as MDAnalysis ships them: ATOM records
only) and of three files of tests/data. mkdssp (4.x, Debian's `dssp` package) wants a HEADER
and a CRYST1 line and non-blank chain ids to read a PDB file: each input is written with them
(chain A where it has none), model 1 only. mkdssp knows residues by the PDB's dictionary, so
the MD force fields' names for standard residues (CHARMM's HSD, HSE, HSP for histidine) are
written as the PDB names them and a terminal OT1 as O, as molfocus reads them by their
backbone. Its P (polyproline) counts as coil, as molfocus reads it. Run from this folder:
python3 make.py."""

STANDARD = {"HSD": "HIS", "HSE": "HIS", "HSP": "HIS", "HID": "HIS", "HIE": "HIS", "HIP": "HIS", "CYX": "CYS"}

import glob
import gzip
import json
import os
import subprocess
import tempfile

EXTRA = ["../adk_open.pdb", "../nmr_neopetrosiamide.pdb", "../writers/cryo_em_cell.pdb"]


def prepared(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = f.read().splitlines()
    out = ["HEADER    MOLFOCUS TEST                           01-JAN-00   XXXX",
           "CRYST1    1.000    1.000    1.000  90.00  90.00  90.00 P 1           1"]
    for line in lines:
        if line.startswith("ENDMDL"):
            break
        if line.startswith(("ATOM  ", "HETATM")):
            line = line.ljust(80)
            if line[21] == " ":
                line = line[:21] + "A" + line[22:]
            name = line[17:20].strip()
            if name in STANDARD:
                line = line[:17] + STANDARD[name].rjust(3) + line[20:]
            if line[12:16].strip() == "OT1":
                line = line[:12] + " O  " + line[16:]
            out.append(line)
    out.append("END")
    return "\n".join(out) + "\n"


def assignment(path):
    with tempfile.TemporaryDirectory() as tmp:
        pdb = os.path.join(tmp, "in.pdb")
        dssp = os.path.join(tmp, "out.dssp")
        with open(pdb, "w") as f:
            f.write(prepared(path))
        run = subprocess.run(["mkdssp", "--output-format", "dssp", pdb, dssp], capture_output=True, text=True)
        if run.returncode != 0:
            return {"error": run.stderr.strip().splitlines()[-1] if run.stderr.strip() else "mkdssp failed"}
        with open(dssp) as f:
            text = f.read().splitlines()
    start = next(i for i, l in enumerate(text) if l.startswith("  #  RESIDUE"))
    residues = []
    for line in text[start + 1:]:
        if line[13] == "!":
            continue
        ss = line[16] if line[16] != " " else "-"
        residues.append({"chain": line[11], "number": int(line[5:10]), "icode": line[10].strip(),
                         "ss": "-" if ss == "P" else ss})
    return {"residues": residues}


version = subprocess.run(["mkdssp", "--version"], capture_output=True, text=True).stdout.split("\n")[0]
files = sorted(glob.glob("*.pdb.gz")) + EXTRA
# Named by their path inside tests/data.
result = {"generator": version, "files": {p[3:] if p.startswith("../") else "dssp/" + p: assignment(p) for p in files}}
with open("mkdssp.json", "w") as f:
    json.dump(result, f, separators=(",", ":"))
ok = sum("residues" in v for v in result["files"].values())
print(ok, "files assigned,", len(files) - ok, "refused")
for name, v in result["files"].items():
    if "error" in v:
        print(name, v["error"])
