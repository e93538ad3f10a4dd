#!/bin/bash
# One task of a SLURM job array rendering a share of a picture's samples: task i renders
# samples i*SPP .. (i+1)*SPP-1 of each pixel's one sequence (--first-sample) of SCENE into
# part-i.exr and its checkpoint part-i.exr.ckpt in the submission folder. merge.sbatch
# combines them afterwards into the picture a single render of all the samples gives.
# Usage: sbatch --array=0-31 render-part.sbatch SCENE SPP
#SBATCH --job-name=octrace-render
#SBATCH --cpus-per-task=1
set -euo pipefail
scene=$1 spp=$2
octrace render "$scene" --first-sample "$((SLURM_ARRAY_TASK_ID * spp))" --spp "$spp" --out "part-$SLURM_ARRAY_TASK_ID.exr" -q
