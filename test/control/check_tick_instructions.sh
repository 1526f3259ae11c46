#!/usr/bin/env bash
# The controller tick's instruction budget (a deterministic stand-in for its execution time: the same binary
# executes the same instructions on every run, on any machine). Runs tick_instruction_profile under callgrind,
# one count per tick, prints count / median / max per kind of tick, and fails when a tick exceeds its budget.
#
# usage: check_tick_instructions.sh <profile binary> <work dir> <budget: any tick> <budget: plain tick> [duration_s
#        [vx vy yaw_rate]]   (a velocity: Pat walks and turns with that command from the first step)
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 <profile binary> <work dir> <max instructions, any tick> <max instructions, plain tick> [duration_s]" >&2
  exit 2
fi
profile=$1 dir=$2 budget_any=$3 budget_plain=$4 duration=${5:-1.0}
shift $(($# < 5 ? $# : 5))
walk=("$@")  # empty, or vx vy yaw_rate
command -v valgrind >/dev/null || { echo "valgrind not found" >&2; exit 2; }
rm -rf "$dir"
mkdir -p "$dir"
valgrind --tool=callgrind --collect-atstart=no --dump-line=no --dump-instr=no \
  --callgrind-out-file="$dir/cg.out" "$profile" "$duration" "${walk[@]}" >"$dir/profile.log" 2>"$dir/valgrind.log" || {
  echo "the profiled run failed:" >&2
  cat "$dir/profile.log" "$dir/valgrind.log" >&2
  exit 1
}
cat "$dir/profile.log"
expected=$(sed -n 's/^ticks \([0-9]*\),.*/\1/p' "$dir/profile.log")
# One "<kind> <instructions>" line per tick dump.
for f in "$dir"/cg.out.*; do
  awk '/^desc: Trigger: Client Request: tick=/ { split($6, k, "="); kind = k[2] }
       /^totals:/ { if (kind != "") print kind, $2 }' "$f"
done >"$dir/ticks.txt"
counted=$(wc -l <"$dir/ticks.txt")
if [ "$counted" -ne "$expected" ]; then
  echo "FAIL: $counted tick counts for $expected ticks" >&2
  exit 1
fi
status=0
printf '%-8s %6s %14s %14s\n' kind ticks median max
for kind in plain tvr mpc mpc+tvr all; do
  if [ "$kind" = all ]; then sel=$(awk '{print $2}' "$dir/ticks.txt"); else
    sel=$(awk -v k="$kind" '$1 == k {print $2}' "$dir/ticks.txt"); fi
  [ -n "$sel" ] || continue
  sorted=$(echo "$sel" | sort -n)
  n=$(echo "$sorted" | wc -l)
  median=$(echo "$sorted" | sed -n "$(((n + 1) / 2))p")
  max=$(echo "$sorted" | tail -1)
  printf '%-8s %6d %14d %14d\n' "$kind" "$n" "$median" "$max"
done
max_any=$(awk '{print $2}' "$dir/ticks.txt" | sort -n | tail -1)
max_plain=$(awk '$1 == "plain" {print $2}' "$dir/ticks.txt" | sort -n | tail -1)
for kind in plain mpc; do
  grep -q "^$kind " "$dir/ticks.txt" || { echo "FAIL: no '$kind' tick was exercised" >&2; status=1; }
done
if [ "$max_any" -gt "$budget_any" ]; then
  echo "FAIL: the worst tick took $max_any instructions, budget $budget_any" >&2
  status=1
fi
if [ -n "$max_plain" ] && [ "$max_plain" -gt "$budget_plain" ]; then
  echo "FAIL: the worst tick without an MPC solve or footstep plan took $max_plain instructions, budget $budget_plain" >&2
  status=1
fi
[ $status -eq 0 ] && echo "within budget: any tick <= $budget_any, plain tick <= $budget_plain instructions"
exit $status
