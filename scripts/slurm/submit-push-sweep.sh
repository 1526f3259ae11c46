#!/usr/bin/env bash
# Submits the push-recovery sweep to Slurm as a job array of N shards plus a merge job that runs when all of
# them succeeded.
#   scripts/slurm/submit-push-sweep.sh [--wait] <pat-sim> <out folder> <shards N> [pat-sim sweep grid options...]
# <out folder> must be on a file system every node sees (it gets shard-0 .. shard-N-1 and merged/). Extra sbatch
# options (partition, account, time limit, CPUs per task) come from the environment: SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ... (sbatch reads them itself), e.g.
#   SBATCH_PARTITION=short SBATCH_TIMELIMIT=00:30:00 scripts/slurm/submit-push-sweep.sh \
#       build/sim_host/pat-sim /shared/$USER/sweep 40 --forces 10:100:10 --directions 0:345.6:14.4 --seeds 5
# With --wait it returns when the merge job has ended, with its exit code (tests, small clusters).
set -euo pipefail
wait_flag=()
if [ "${1:-}" = "--wait" ]; then wait_flag=(--wait); shift; fi
if [ $# -lt 3 ]; then
  sed -n '2,12p' "$0" >&2
  exit 2
fi
pat_sim="$(realpath "$1")"; out="$(realpath -m "$2")"; shards="$3"; shift 3
case "$shards" in ''|*[!0-9]*) echo "shards must be a positive integer, got '$shards'" >&2; exit 2;; esac
[ "$shards" -ge 1 ] || { echo "shards must be >= 1" >&2; exit 2; }
[ -x "$pat_sim" ] || { echo "not an executable: $pat_sim" >&2; exit 2; }
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$out"
export PAT_SIM="$pat_sim" SWEEP_OUT="$out" SWEEP_ARGS="$*"
array_job=$(sbatch --parsable --array="0-$((shards - 1))" --output="$out/slurm-%A_%a.out" \
            --export=ALL "$here/push-sweep-shard.sbatch")
array_job="${array_job%%;*}"
echo "submitted array job $array_job ($shards shards) into $out"
sbatch --parsable "${wait_flag[@]}" --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
       --output="$out/slurm-merge-%j.out" --export=ALL "$here/push-sweep-merge.sbatch" > "$out/merge-job-id"
echo "merge job $(head -1 "$out/merge-job-id"): $out/merged"
