#!/bin/bash
# Merge job, run after the whole array succeeded:
#   sbatch --dependency=afterok:<array job id> --export=ALL,OUT=out/magnet_count .ci/slurm/merge.sbatch
# Writes OUT/merged/, byte-identical to a single-machine `studies run`.
#SBATCH --job-name=rmct-merge
#SBATCH --output=slurm-%j-merge.out
set -euo pipefail
STUDIES="${STUDIES:-studies}"
exec "$STUDIES" merge "$OUT" --out "$OUT/merged"
