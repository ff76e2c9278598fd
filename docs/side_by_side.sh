#!/usr/bin/env bash
# Renders one view sharp, with coverage depth of field and with the 256-sample reference, side
# by side: docs/side_by_side.sh OUTPUT.png RENDER-OPTIONS... (docs/modes.sh, docs/cartoon.sh).
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
output="$1"
shift
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
out="$(mktemp -d)"
"$bin" render "$@" --dof off -o "$out/sharp.png"
"$bin" render "$@" --dof coverage -o "$out/coverage.png"
"$bin" render "$@" --dof reference --samples 256 -o "$out/reference.png"
convert "$out/sharp.png" "$out/coverage.png" "$out/reference.png" +append "$output"
rm -r "$out"
echo "wrote $output"
