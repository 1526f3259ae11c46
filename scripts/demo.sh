#!/usr/bin/env bash
# The README's main command (after `make build`): the default demonstration. Pat steps in place under the full
# controller (the paper's 0.6 s gait, pat.cfg), then the paper's Fig. 4(b) push (125 N toward +y for 20 ms during a
# right swing) under each strategy, on the 0.4 s gait (pat-0.4s-gait.cfg): with the paper's gait no force shows
# Fig. 4(b)'s contrast here (docs/experiments/push-recovery.md);
# every run also as an MCAP log (Foxglove, pat-sim view). Then the figures: Fig. 4(b) snapshots and Fig. 4(a) foot
# paths with the stepping regions (tools/replay/figures.mjs, from the logs), the replay page in headless Chromium
# at two instants (tools/replay/check_page.mjs), and a small push sweep's polar plots (pat-sim sweep).
set -uo pipefail
build=${1:-build}
out=${RMPWBC_DEMO_OUT:-out/demo}
src=$(cd "$(dirname "$0")/.." && pwd)
sim="$build/sim_host/pat-sim"
mkdir -p "$out"
echo "== 1. stepping in place for 10 s (estimated state, HAL motor bus, emulated MIT-mode motors)"
"$sim" step --duration 10 --out "$out/step" --log "$out/step/step.mcap"
step_rc=$?
for strategy in baseline no-avoidance proposed; do
  echo
  echo "== push 125 N, strategy $strategy (0.4 s gait, sim_host/config/pat-0.4s-gait.cfg)"
  "$sim" push --config "$src/sim_host/config/pat-0.4s-gait.cfg" --push-start 2.14 --push-force 125 \
              --strategy "$strategy" --duration 6 --out "$out/push-$strategy" \
              --log "$out/push-$strategy/push.mcap"
done
echo
echo "== figures from the logs (Fig. 4(b) snapshots, Fig. 4(a) foot paths with the stepping regions)"
node "$src/tools/replay/figures.mjs" "$out/figures" baseline="$out/push-baseline/push.mcap" \
     no-avoidance="$out/push-no-avoidance/push.mcap" proposed="$out/push-proposed/push.mcap" || step_rc=1
echo
echo "== the replay page in headless Chromium (pat-sim view), proposed strategy, before and after the push"
node "$src/tools/replay/check_page.mjs" "$sim" "$out/push-proposed/push.mcap" "$out/figures" 2.0,2.6 || step_rc=1
echo
echo "== a small push sweep (polar plots of the successful pushes; the paper's size: make sweep)"
"$sim" sweep --forces 50:125:25 --directions 0:270:90 --seeds 1 --out "$out/sweep" | tail -n 12
echo
echo "results: $out/ (step/, push-*/: CSV with <scenario>_columns.csv units, JSON, SVG, push.mcap logs);"
echo "figures: $out/figures/ (fig4b_snapshots.svg, fig4a_foot_paths.svg, replay_*.png), $out/sweep/sweep.svg"
echo "open a log: foxglove (File > Open local file: $out/push-proposed/push.mcap) or $sim view $out/push-proposed/push.mcap"
exit $step_rc
