#!/bin/bash
# A molfocus movie rendered by a Slurm job array: array task K of N renders the K-th of N equal
# parts of the movie into parts/ (PNG frames and a manifest), and one job joins them into the
# movie once every task has succeeded:
#
#   jobid=$(sbatch --parsable --array=1-16 docs/record-array.sbatch)
#   sbatch --dependency=afterok:$jobid --wrap "molfocus join parts/ -o movie.mp4"
#
# A task that failed or was cut off is run again alone (sbatch --array=7 ...): `molfocus join`
# names every part that is missing or unfinished and writes nothing until all are there. The
# frames are those `molfocus record` writes on one machine, whatever N is.
#
# Edit the settings below, or set them in the environment (sbatch --export=ALL,WIDTH=3840,...).
#SBATCH --job-name=molfocus-movie
#SBATCH --gpus=1
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=molfocus-%A_%a.log
set -euo pipefail

MOLFOCUS=${MOLFOCUS:-molfocus}
CAMERA_PATH=${CAMERA_PATH:-examples/adk_flythrough.ron}
PARTS=${PARTS:-parts}
WIDTH=${WIDTH:-1920}
HEIGHT=${HEIGHT:-1080}
FPS=${FPS:-30}

"$MOLFOCUS" record "$CAMERA_PATH" --width "$WIDTH" --height "$HEIGHT" --fps "$FPS" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" -o "$PARTS" ${MOLFOCUS_OPTIONS:-}
