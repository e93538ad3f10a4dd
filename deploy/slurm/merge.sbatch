#!/bin/bash
# Merges the checkpoints render-part.sbatch's tasks wrote (part-*.exr.ckpt in the
# submission folder) into final.exr and final.ckpt. Submit it with
# --dependency=afterok:ARRAY_JOB_ID so that it runs only once every task has succeeded.
# Usage: sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch
#SBATCH --job-name=octrace-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
octrace merge part-*.exr.ckpt --out final.exr --checkpoint final.ckpt
