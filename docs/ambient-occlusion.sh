#!/usr/bin/env bash
# Renders docs/ambient-occlusion.png, the README's picture: adk_open.pdb in the moderate standard
# view (1280x720, lit), without (left) and with (right) ambient occlusion, sharp (top) and with
# coverage depth of field (bottom), each cropped to the molecule.
# Run from the repository root after `cargo build --release`; needs ImageMagick's `convert`.
set -euo pipefail
output="${1:-docs/ambient-occlusion.png}"
bin="${CARGO_TARGET_DIR:-target}/release/molfocus"
out="$(mktemp -d)"
view=(tests/data/adk_open.pdb --style spheres --color element --eye -3.7,9.6,134.3 --target -3.7,9.6,14.3
    --fov 40 --focus-distance 120 --aperture 10 --width 1280 --height 720)
for ao in off on; do
    for dof in off coverage; do
        "$bin" render "${view[@]}" --ao "$ao" --dof "$dof" -o "$out/$dof-$ao.png"
        convert "$out/$dof-$ao.png" -crop 460x560+405+130 +repage "$out/$dof-$ao.png"
    done
done
convert -background white \( "$out/off-off.png" "$out/off-on.png" -splice 4x0 +append -chop 4x0 \) \
    \( "$out/coverage-off.png" "$out/coverage-on.png" -splice 4x0 +append -chop 4x0 \) \
    -splice 0x4 -append -chop 0x4 "$output"
rm -r "$out"
echo "wrote $output"
