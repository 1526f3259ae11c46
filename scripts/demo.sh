#!/usr/bin/env bash
# The README's main command (after `make build`): the default demonstration. Pat steps in place under the full
# controller, then the paper's Fig. 4 push (125 N toward +y for 20 ms during a right swing) under each strategy.
set -uo pipefail
build=${1:-build}
out=${RMPWBC_DEMO_OUT:-out/demo}
sim="$build/sim_host/app/pat-sim"
mkdir -p "$out"
echo "== 1. stepping in place for 10 s (estimated state, HAL motor bus, emulated MIT-mode motors)"
"$sim" step --duration 10 --out "$out/step"
step_rc=$?
for strategy in baseline no-avoidance proposed; do
  echo
  echo "== push 125 N, strategy $strategy"
  "$sim" push --push-force 125 --strategy "$strategy" --duration 6 --out "$out/push-$strategy"
done
echo
echo "results and figures: $out/ (step/step.svg, push-*/push.svg, push-*/push_feet.svg; CSV time series, JSON summaries)"
exit $step_rc
