#!/bin/bash
# One shard of a study per array task. Submit with, e.g.:
#   sbatch --array=1-8 --export=ALL,STUDY=studies/magnet_count.toml,OUT=out/magnet_count .ci/slurm/shards.sbatch
# `studies run` reads SLURM_ARRAY_TASK_ID / _COUNT / _MIN and writes OUT/shard-I-of-N/.
#SBATCH --job-name=rmct-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
STUDIES="${STUDIES:-studies}"
exec "$STUDIES" run "$STUDY" --out "$OUT" --jobs "${SLURM_CPUS_PER_TASK:-1}"
