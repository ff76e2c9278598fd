#!/usr/bin/env bash
# Renders docs/cartoon.png, the README's cartoon picture: adk_open.pdb in its opening look
# (cartoon, ambient occlusion, the oriented view) coloured by secondary structure, sharp, with
# coverage depth of field and with the 256-sample reference, side by side.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
exec bash docs/side_by_side.sh docs/cartoon.png tests/data/adk_open.pdb --color ss --aperture 8 --width 400 --height 360
