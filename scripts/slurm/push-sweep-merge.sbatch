#!/usr/bin/env bash
# Merges the shards of a push-recovery sweep into $SWEEP_OUT/merged (Table I, polar plots, force curves); runs
# after every array task succeeded (submit-push-sweep.sh submits it with --dependency=afterok).
#SBATCH --job-name=push-sweep-merge
#SBATCH --ntasks=1
set -euo pipefail
shopt -s nullglob
shards=("$SWEEP_OUT"/shard-*)
exec "$PAT_SIM" sweep-merge --out "$SWEEP_OUT/merged" "${shards[@]}"
