#!/usr/bin/env bash
# Instructions per controller tick of the scaling replay (test/collision/collision_scaling_profile.cpp) under
# callgrind: deterministic for a given binary and input, so the scaling figure does not depend on the machine's
# load. Writes <out>/scaling_instructions.csv (method,pairs,ticks,instructions,instructions_per_tick).
#
# usage: collision-scaling-instructions.sh <profile binary> <out dir> [duration_s, default 0.5]
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 <collision_scaling_profile> <out dir> [duration_s]" >&2
  exit 2
fi
profile=$1 out=$2 duration=${3:-0.5}
command -v valgrind >/dev/null || { echo "valgrind not found (apt-get install valgrind)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
valgrind --tool=callgrind --collect-atstart=no --dump-line=no --dump-instr=no \
  --callgrind-out-file="$work/cg.out" "$profile" "$duration" >"$work/profile.log" 2>"$work/valgrind.log" || {
  echo "the profiled run failed:" >&2
  cat "$work/profile.log" "$work/valgrind.log" >&2
  exit 1
}
{
  echo "method,pairs,ticks,instructions,instructions_per_tick"
  for f in "$work"/cg.out.*; do
    awk '/^desc: Trigger: Client Request: scaling=/ { split($NF, a, "="); split(a[2], k, ":"); m = k[1]; p = k[2]; t = k[3] }
         /^totals:/ { if (m != "") printf "%s,%s,%s,%s,%.1f\n", m, p, t, $2, $2 / t }' "$f"
  done | sort -t, -k1,1 -k2,2n
} >"$out/scaling_instructions.csv"
lines=$(($(wc -l <"$out/scaling_instructions.csv") - 1))
expected=$(grep -c " ticks " "$work/profile.log")
if [ "$lines" -ne "$expected" ]; then
  echo "FAIL: $lines instruction counts for $expected configurations" >&2
  exit 1
fi
cat "$out/scaling_instructions.csv"
