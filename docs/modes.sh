#!/usr/bin/env bash
# Renders docs/modes.png, the README's picture: adk_open.pdb in the strong standard view,
# sharp, with coverage depth of field and with the 256-sample reference, side by side.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
out="$(mktemp -d)"
view=(tests/data/adk_open.pdb --eye -3.7,9.6,134.3 --target -3.7,9.6,14.3 --fov 40
      --focus-distance 120 --aperture 30 --width 400 --height 360)
"$bin" render "${view[@]}" --dof off -o "$out/sharp.png"
"$bin" render "${view[@]}" --dof coverage -o "$out/coverage.png"
"$bin" render "${view[@]}" --dof reference --samples 256 -o "$out/reference.png"
convert "$out/sharp.png" "$out/coverage.png" "$out/reference.png" +append docs/modes.png
rm -r "$out"
echo "wrote docs/modes.png"
