#!/usr/bin/env bash
# Issue 26's walking table: pat-sim walk on the shipped pat.cfg (estimated state, the MIT-CAN path: pat-sim walk's
# default), one run per motion and seed, and the criteria per motion: no fall, no safety stop, no leg collision,
# velocity error RMS <= 0.05 m/s and yaw-rate error RMS <= 0.1 rad/s per gait cycle (from the true CoM and yaw,
# two steps from a touchdown to the next of the same foot, in the cycle's heading frame), counted from 2 s after
# each command began (pat_velocity_tracking.hpp).
#
# The motions follow the configured limits ([walk] of the configuration): forward at max_vx_forward, backward at
# max_vx_backward, sideways at +-max_vy, turning in place at +-max_yaw_rate, and a course that changes the command
# every 5 s across those values (written to <out>/course.csv).
#
# usage: scripts/walk-tracking.sh [--pat-sim BIN] [--config FILE] [--seeds "1 2 3 4 5"] [--duration 60]
#                                 [--jobs 2] [--out DIR] [--motions "forward backward ..."] [--vy V]
#   --vy V      sideways runs (and the course's sideways legs) at V instead of max_vy: finding the limit
#   --motions   a subset of: forward backward left right turn-left turn-right course in-place
#               (in-place: a zero walk command, stepping in place measured the same way; a reference row, not a
#               criterion: the issue asks nothing of it)
#   --table-only  print the table of <out>/runs.csv again without running
# Prints the table (and writes <out>/runs.csv, one row per run, and <out>/table.txt). Exit 0 when every motion met
# the criteria, 1 otherwise, 2 on bad usage.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
pat_sim=$here/build/sim_host/pat-sim
config=$here/sim_host/config/pat.cfg
seeds="1 2 3 4 5"
duration=60
jobs=2
out=
motions="forward backward left right turn-left turn-right course in-place"
vy_override=
table_only=
while [ $# -gt 0 ]; do
  case $1 in
    --pat-sim) pat_sim=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --motions) motions=$2; shift 2 ;;
    --vy) vy_override=$2; shift 2 ;;
    --table-only) table_only=1; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "walk-tracking.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$pat_sim" ] || { echo "walk-tracking.sh: no pat-sim at $pat_sim (build it: cmake --build build --target pat-sim)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d /tmp/walk-tracking.XXXXXX)
mkdir -p "$out/logs"

# A value of the [walk] section: "key = value  # comment".
walk_value() {
  awk -v key="$1" '/^\[/ { section = $0 } section == "[walk]" && $1 == key && $2 == "=" { print $3; exit }' "$config"
}
vx_fwd=$(walk_value max_vx_forward)
vx_back=$(walk_value max_vx_backward)
vy=${vy_override:-$(walk_value max_vy)}
wz=$(walk_value max_yaw_rate)
for v in "$vx_fwd" "$vx_back" "$vy" "$wz"; do
  [ -n "$v" ] || { echo "walk-tracking.sh: $config has no complete [walk] section" >&2; exit 2; }
done

# The course: every 5 s a new command, each motion of the table twice, in an order that changes direction.
cat >"$out/course.csv" <<EOF
# issue 26's course: the command changes every 5 s across the configured limits (scripts/walk-tracking.sh)
time_s,vx_mps,vy_mps,yaw_rate_radps
0,$vx_fwd,0,0
5,0,$vy,0
10,-$vx_back,0,0
15,0,-$vy,0
20,0,0,$wz
25,0,0,-$wz
30,$vx_fwd,0,0
35,0,-$vy,0
40,-$vx_back,0,0
45,0,$vy,0
50,0,0,-$wz
55,0,0,$wz
EOF

args_of() {
  case $1 in
    forward) echo "--vx $vx_fwd" ;;
    backward) echo "--vx -$vx_back" ;;
    left) echo "--vy $vy" ;;
    right) echo "--vy -$vy" ;;
    turn-left) echo "--yaw-rate $wz" ;;
    turn-right) echo "--yaw-rate -$wz" ;;
    course) echo "--profile $out/course.csv" ;;
    in-place) echo "--vx 0" ;;
    *) echo "walk-tracking.sh: unknown motion '$1'" >&2; return 1 ;;
  esac
}

# One run: the summary pat-sim prints, parsed into a CSV row.
run_one() {
  local motion=$1 seed=$2 log=$out/logs/$1_seed$2.txt
  # shellcheck disable=SC2046
  "$pat_sim" walk --config "$config" --duration "$duration" --seed "$seed" $(args_of "$motion") >"$log" 2>&1 || true
  awk -v motion="$motion" -v seed="$seed" '
    /^walk: / { status = $2 }
    /velocity tracking over/ {
      for (i = 1; i <= NF; ++i) {
        if ($i == "over") cycles = $(i + 1)
        if ($i == "RMS" && lin == "") { lin = $(i + 1); linmax = $(i + 4) }
        if ($i == "rate") { yaw = $(i + 1); yawmax = $(i + 4) }
      }
      gsub(/[(),]/, "", linmax); gsub(/[(),]/, "", yawmax)
    }
    /per axis of the heading frame/ {
      for (i = 1; i <= NF; ++i) {
        if ($i == "forward") { fwd = $(i + 3); fwdmean = $(i + 6) }
        if ($i == "lateral") { lat = $(i + 2); latmean = $(i + 5) }
      }
      gsub(/[(),]/, "", fwdmean); gsub(/[(),]/, "", latmean)
    }
    /fell \(base below/ { fell = 1 }
    /safety stop at/ { stop = 1 }
    /leg self-collisions/ { collisions = $3 }
    END {
      printf "%s,%s,%s,%s,%s,%s,%s,%s,%d,%d,%s,%s,%s,%s,%s\n", motion, seed, status, cycles, lin, linmax, yaw, yawmax,
             fell, stop, collisions, fwd, fwdmean, lat, latmean
    }' "$log"
}
export -f run_one args_of
export pat_sim config duration out vx_fwd vx_back vy wz

started=$(date +%s)
if [ -z "$table_only" ]; then
{
  for m in $motions; do
    for s in $seeds; do echo "$m $s"; done
  done
} | xargs -P "$jobs" -n 2 bash -c 'run_one "$0" "$1"' >"$out/runs.unsorted"
{
  echo "motion,seed,status,cycles,velocity_rms_mps,velocity_max_mps,yaw_rate_rms_radps,yaw_rate_max_radps,fell,safety_stop,self_collisions,forward_rms_mps,forward_mean_mps,lateral_rms_mps,lateral_mean_mps"
  # In the order of the motions given, seeds ascending.
  for m in $motions; do grep "^$m," "$out/runs.unsorted" | sort -t, -k2,2n; done
} >"$out/runs.csv"
rm -f "$out/runs.unsorted"
wall=$(($(date +%s) - started))
echo "$wall" >"$out/wall_s"
fi
wall=$(cat "$out/wall_s" 2>/dev/null || echo 0)

awk -F, -v cfg="$config" -v dur="$duration" -v seeds="$seeds" -v wall="$wall" \
    -v fwd="$vx_fwd" -v back="$vx_back" -v vy="$vy" -v wz="$wz" '
  NR == 1 { next }
  {
    m = $1
    if (!(m in n)) { order[++k] = m; worst_lin[m] = 0; worst_yaw[m] = 0; max_lin[m] = 0; max_yaw[m] = 0 }
    n[m]++
    cycles[m] += $4
    if ($5 == "" || $4 == 0) missing[m]++
    if ($5 + 0 > worst_lin[m]) worst_lin[m] = $5 + 0
    if ($6 + 0 > max_lin[m]) max_lin[m] = $6 + 0
    if ($7 + 0 > worst_yaw[m]) worst_yaw[m] = $7 + 0
    if ($8 + 0 > max_yaw[m]) max_yaw[m] = $8 + 0
    sum_lin[m] += $4 * $5 * $5; sum_yaw[m] += $4 * $7 * $7
    falls[m] += $9; stops[m] += $10; coll[m] += $11
    if ($5 + 0 > 0.05) over_lin[m]++
    if ($7 + 0 > 0.1) over_yaw[m]++
    if ($12 + 0 > worst_fwd[m]) worst_fwd[m] = $12 + 0
    if ($14 + 0 > worst_lat[m]) worst_lat[m] = $14 + 0
  }
  END {
    printf "pat-sim walk, %s s per run, seeds %s, %s, estimated state, MIT-CAN path (%d s wall)\n", dur, seeds, cfg, wall
    printf "commands: forward %s m/s, backward %s m/s, sideways +-%s m/s, turning +-%s rad/s; course: every 5 s\n", fwd, back, vy, wz
    printf "error per gait cycle, from 2 s after each command; RMS: worst run (pooled over the runs)\n"
    printf "(fwd, lat: RMS of the forward and lateral parts of the linear error, worst run, heading frame)\n"
    printf "%-11s %5s %6s %17s %9s %6s %6s %17s %9s %6s %6s %10s %s\n", "motion", "runs", "cycles", "vel RMS [m/s]",
           "vel max", "fwd", "lat", "yaw RMS [rad/s]", "yaw max", "falls", "stops", "collisions", "verdict"
    bad_all = 0
    for (i = 1; i <= k; ++i) {
      m = order[i]
      ok = falls[m] == 0 && stops[m] == 0 && coll[m] == 0 && over_lin[m] == 0 && over_yaw[m] == 0 && missing[m] == 0
      if (!ok && m != "in-place") bad_all = 1
      printf "%-11s %5d %6d %7.3f (%7.3f) %9.3f %6.3f %6.3f %7.3f (%7.3f) %9.3f %6d %6d %10d %s\n", m, n[m], cycles[m],
             worst_lin[m], (cycles[m] > 0 ? sqrt(sum_lin[m] / cycles[m]) : 0), max_lin[m], worst_fwd[m], worst_lat[m],
             worst_yaw[m],
             (cycles[m] > 0 ? sqrt(sum_yaw[m] / cycles[m]) : 0), max_yaw[m], falls[m], stops[m], coll[m],
             (m == "in-place" ? (ok ? "pass (reference)" : "fails (reference)") : (ok ? "pass" : "FAIL"))
    }
    printf "criteria: no fall, no safety stop, no leg collision, RMS <= 0.05 m/s and <= 0.1 rad/s in every run (in-place not counted): %s\n",
           (bad_all ? "NOT MET" : "met")
    exit bad_all
  }' "$out/runs.csv" | tee "$out/table.txt"
status=${PIPESTATUS[0]}
echo "runs: $out/runs.csv, logs: $out/logs/"
exit "$status"
