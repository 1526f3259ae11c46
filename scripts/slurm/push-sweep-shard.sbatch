#!/usr/bin/env bash
# One array task of the push-recovery sweep: shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT.
# Submitted by scripts/slurm/submit-push-sweep.sh, which exports PAT_SIM (the pat-sim binary), SWEEP_OUT (a folder
# on a file system every node sees) and SWEEP_ARGS (the grid options of pat-sim sweep). A task that is killed or
# pre-empted and re-queued continues from its shard's trials.csv.
#SBATCH --job-name=push-sweep
#SBATCH --ntasks=1
set -euo pipefail
shard="${SLURM_ARRAY_TASK_ID:?not an array task}/${SLURM_ARRAY_TASK_COUNT:?}"
threads="${SLURM_CPUS_PER_TASK:-1}"
# shellcheck disable=SC2086  # SWEEP_ARGS is a list of options
exec "$PAT_SIM" sweep $SWEEP_ARGS --shard "$shard" --threads "$threads" \
  --out "$SWEEP_OUT/shard-$SLURM_ARRAY_TASK_ID"
