#!/usr/bin/env bash
# Renders docs/modes.png, the README's picture: adk_open.pdb in the strong standard view as
# spheres, sharp, with coverage depth of field and with the 256-sample reference, side by side.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
exec bash docs/side_by_side.sh docs/modes.png tests/data/adk_open.pdb --style spheres --ao off --color element \
    --eye -3.7,9.6,134.3 --target -3.7,9.6,14.3 --fov 40 --focus-distance 120 --aperture 30 --width 400 --height 360
