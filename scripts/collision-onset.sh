#!/usr/bin/env bash
# When do the legs of a sweep's collision trials first touch? Re-runs every trial of a push sweep that had a leg
# collision (sweep.csv column `collisions`) as `pat-sim push` with the sweep's own configuration (sweep.cfg beside
# sweep.csv) and prints, per trial, the first tick with the legs in contact (in_collision), the support phase then
# (swing: one foot down; double; flight), the base height, the safety supervisor's stop and the fall, and a summary:
# how many first touched during a swing before any stop (the collision RMPs did not keep the swing leg clear) and how
# many at or after the stop, as the robot went down.
#   scripts/collision-onset.sh <pat-sim> <sweep-folder> [strategy]      (strategy: proposed by default)
# Stepping-in-place sweeps only (a walking sweep's trials are not `pat-sim push` runs). Exit 2 on bad input.
set -uo pipefail
usage() { echo "usage: collision-onset.sh <pat-sim> <sweep-folder> [baseline|proposed|no-avoidance]" >&2; exit 2; }
[ $# -ge 2 ] && [ $# -le 3 ] || usage
sim=$1 dir=$2 strategy=${3:-proposed}
[ -x "$sim" ] || { echo "collision-onset: $sim is not an executable pat-sim" >&2; exit 2; }
csv=$dir/sweep.csv cfg=$dir/sweep.cfg json=$dir/sweep.json
for f in "$csv" "$cfg" "$json"; do [ -f "$f" ] || { echo "collision-onset: no $f (a pat-sim sweep --out folder?)" >&2; exit 2; }; done
case $strategy in baseline|proposed|no-avoidance) ;; *) usage ;; esac
if grep -q '"walk_vx_mps"' "$json"; then
  echo "collision-onset: $dir is a walking sweep (walk_vx_mps in sweep.json): its trials are not pat-sim push runs" >&2
  exit 2
fi
state_flag=()
grep -q '"state": *"true"' "$json" && state_flag=(--true-state)
window=$(sed -n 's/.*"evaluation_window_s": *\([0-9.]*\).*/\1/p' "$json" | head -n 1)
[ -n "$window" ] || { echo "collision-onset: no evaluation_window_s in $json" >&2; exit 2; }

work=$(mktemp -d /tmp/collision-onset.XXXXXX)
trap 'rm -rf "$work"' EXIT
# The trials: strategy,force,direction,instant,push_time,seed with collisions > 0 (columns by name).
awk -F, -v s="$strategy" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
     $c["strategy"] == s && $c["collisions"] > 0 { print $c["force_n"], $c["direction_deg"], $c["instant"], $c["push_time_s"], $c["seed"] }' \
  "$csv" > "$work/trials.txt"
n=$(wc -l < "$work/trials.txt")
echo "collision-onset: $n $strategy trials with a leg collision in $csv"
[ "$n" -gt 0 ] || exit 0
printf '%-7s %6s %5s %5s  %-8s %-7s %7s %8s %8s %9s\n' instant dir_deg force seed contact_s phase base_z stop_s fall_s contact-stop
k=0
while read -r force direction instant push_time seed; do
  k=$((k + 1))
  duration=$(awk -v p="$push_time" -v w="$window" 'BEGIN { printf "%.3f", p + w }')
  out=$work/trial
  rm -rf "$out"
  "$sim" push --config "$cfg" "${state_flag[@]}" --strategy "$strategy" --push-force "$force" \
        --push-direction "$direction" --push-start "$push_time" --seed "$seed" --duration "$duration" \
        --out "$out" > "$work/push.out" 2>&1
  rc=$?
  [ "$rc" -le 1 ] || { echo "collision-onset: pat-sim push failed (exit $rc): $(tail -n 2 "$work/push.out")" >&2; exit 2; }
  awk -F, -v inst="$instant" -v dir="$direction" -v f="$force" -v seed="$seed" '
    NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    stop == "" && $c["safety_state"] != 0 { stop = $c["t"] }
    fall == "" && $c["q_pz"] < 0.25 { fall = $c["t"] }
    contact == "" && $c["in_collision"] == 1 {
      contact = $c["t"]; z = $c["q_pz"]
      phase = ($c["contact_l"] == 1 && $c["contact_r"] == 1) ? "double" : ($c["contact_l"] != $c["contact_r"] ? "swing" : "flight")
    }
    END {
      if (contact == "") { printf "%-7s %6s %5s %5s  no contact in the re-run\n", inst, dir, f, seed; exit }
      d = (stop == "") ? "no stop" : sprintf("%+.0f ms", 1000 * (contact - stop))
      printf "%-7s %6s %5s %5s  %-8.3f %-7s %7.3f %8s %8s %9s\n", inst, dir, f, seed, contact, phase, z,
             stop == "" ? "-" : sprintf("%.3f", stop), fall == "" ? "-" : sprintf("%.3f", fall), d
      class = (phase == "swing" && (stop == "" || contact < stop)) ? "swing-before-stop" : ((stop != "" && contact >= stop) ? "at-or-after-stop" : "other-before-stop")
      print class > "/dev/stderr"
    }' "$out/push.csv" 2>> "$work/classes.txt"
  printf 'collision-onset: %d of %d\r' "$k" "$n" >&2
done < "$work/trials.txt"
echo >&2
swing=$(grep -c '^swing-before-stop$' "$work/classes.txt")
after=$(grep -c '^at-or-after-stop$' "$work/classes.txt")
other=$(grep -c '^other-before-stop$' "$work/classes.txt")
echo "collision-onset: first contact during a swing before any stop: $swing; at or after the safety stop: $after;" \
     "in double support or flight before the stop: $other (of $n)"
