#!/usr/bin/env bash
# The README's pocket figure: HIV-1 protease (PDB 1HVR) with its inhibitor in focus, the
# catalytic aspartates and flap isoleucines labelled, two hydrogen bonds measured.
# Run from the repository root after `cargo build --release`.
set -euo pipefail
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
render() {
  "$bin" render tests/data/1hvr.pdb --width 1280 --height 720 \
    --style cartoon --style ball-and-stick:"resname XK2" --style licorice:"resid 25 50 and sidechain" \
    --eye=-53.6,-9.3,59.4 --target=-9.2,15.9,27.9 --up=-0.501,0.866,-0.012 \
    --dof coverage --focus "resname XK2" --f-number 2 \
    --label "protein and resid 25 50" --label "resname XK2:{resname}" \
    --distance "chain A and resid 25 and name OD1" "resname XK2 and name O5" \
    --distance "chain B and resid 25 and name OD1" "resname XK2 and name O4" "$@"
}
render --background 255,255,255 -o docs/pocket.png
render --background transparent -o docs/pocket-transparent.png
render --look illustrative -o docs/pocket-illustrative.png
