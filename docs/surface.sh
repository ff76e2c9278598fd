#!/usr/bin/env bash
# The README's surface figure: HIV-1 protease (PDB 1HVR), chain B as its solvent-excluded
# surface and chain A as cartoon, the inhibitor as ball-and-stick in focus at f/2, in the
# sharp frame, coverage and the 256-sample reference.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
render() {
  "$bin" render tests/data/1hvr.pdb --width 640 --height 360 \
    --style cartoon --style surface:"protein and chain B" --style ball-and-stick:"resname XK2" \
    --eye=-60.3,-13.1,64.1 --target=-9.2,15.9,27.9 --up=-0.501,0.866,-0.012 \
    --focus "resname XK2" --f-number 2 --background 255,255,255 "$@"
}
out=$(mktemp -d)
render --dof off -o "$out/sharp.png"
render --dof coverage -o "$out/coverage.png"
render --dof reference --samples 256 -o "$out/reference.png"
# Side by side (ImageMagick).
convert "$out/sharp.png" "$out/coverage.png" "$out/reference.png" +append docs/surface.png
rm -r "$out"
