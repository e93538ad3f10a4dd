#!/bin/bash
# One task of a SLURM job array rendering a share of a picture's samples: task i renders
# SCENE with seed i and SPP samples per pixel into part-i.exr and its checkpoint
# part-i.exr.ckpt in the submission folder. merge.sbatch combines them afterwards.
# Usage: sbatch --array=0-31 render-part.sbatch SCENE SPP
#SBATCH --job-name=octrace-render
#SBATCH --cpus-per-task=1
set -euo pipefail
scene=$1 spp=$2
octrace render "$scene" --seed "$SLURM_ARRAY_TASK_ID" --spp "$spp" --out "part-$SLURM_ARRAY_TASK_ID.exr" -q
