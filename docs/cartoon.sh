#!/usr/bin/env bash
# Renders docs/cartoon.png, the README's cartoon picture: adk_open.pdb in its opening look
# (cartoon, ambient occlusion, the oriented view) coloured by secondary structure, sharp, with
# coverage depth of field and with the 256-sample reference, side by side.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
out="$(mktemp -d)"
view=(tests/data/adk_open.pdb --color ss --aperture 8 --width 400 --height 360)
"$bin" render "${view[@]}" --dof off -o "$out/sharp.png"
"$bin" render "${view[@]}" --dof coverage -o "$out/coverage.png"
"$bin" render "${view[@]}" --dof reference --samples 256 -o "$out/reference.png"
convert "$out/sharp.png" "$out/coverage.png" "$out/reference.png" +append docs/cartoon.png
rm -r "$out"
echo "wrote docs/cartoon.png"
