#!/usr/bin/env bash
# Runs every benchmark executable the build registered (build/benchmarks.txt) and keeps their JSON output.
set -euo pipefail
build=${1:-build}
out="$build/bench-results"
mkdir -p "$out"
if [ ! -s "$build/benchmarks.txt" ]; then echo "no benchmarks registered"; exit 0; fi
while read -r name; do
  [ -n "$name" ] || continue
  echo "== $name"
  "$build/bench/$name" --benchmark_out="$out/$name.json" --benchmark_out_format=json \
    --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_report_aggregates_only=true
done < "$build/benchmarks.txt"
echo "results: $out/"
