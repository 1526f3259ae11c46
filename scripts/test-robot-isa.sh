#!/usr/bin/env bash
# Part of `make test`: the QP solver's tests in the build that `make bench` times (the robot computer's instruction
# set, x86-64-v3, when this machine runs it), so that the solver whose timing is claimed is also the one checked.
# Only the QP tests: the whole suite in a second configuration would double the test time.
set -euo pipefail
build=$1
march=$2
jobs=${3:-2}
if [ -z "$march" ]; then
  echo "test-robot-isa: no robot instruction set on this machine; the portable build above is the benchmarked one"
  exit 0
fi
echo "== QP tests built with -march=$march ($build/)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRMPWBC_MARCH="$march" >/dev/null
cmake --build "$build" -j "$jobs" --target test_qp
cd "$build" && ctest --output-on-failure -j "$jobs" -L qp
