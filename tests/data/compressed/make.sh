#!/usr/bin/env bash
# Writes tests/data/compressed/ from files in tests/data with the formats' own C tools (bzip2,
# xz, zstd: apt-get install bzip2 xz-utils zstd), at their default levels, so that the tests
# read what those tools write. Run from the repository root; the outputs are committed.
set -euo pipefail
out=tests/data/compressed
for f in adk_open.pdb 4x8u.pdbx two_water_gro_multiframe.gro nmr_neopetrosiamide.pdb; do
  bzip2 -c "tests/data/$f" > "$out/$f.bz2"
  xz -c "tests/data/$f" > "$out/$f.xz"
  zstd -q -c "tests/data/$f" > "$out/$f.zst"
done
