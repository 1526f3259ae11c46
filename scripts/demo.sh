#!/usr/bin/env bash
# The README's main command (after `make build`): the default demonstration, on the shipped configuration (the
# paper's 0.6 s gait, pat.cfg). Pat steps in place under the full controller, walks forward at 0.2 m/s, then takes
# the paper's Fig. 4(b) push under each strategy: 80 N toward +y (the left, stance foot's side) for 20 ms in the
# double stance before a right swing (T1), seed 101, one of the seeds where the case holds (6 of 10 training seeds,
# 10 of 20 held-out ones: docs/experiments/push-recovery.md): the baseline cannot cross and falls, the extended
# region crosses, colliding without the collision RMPs and cleanly with them. Every run also as an MCAP log
# (Foxglove, pat-sim view). Then the figures: Fig. 4(b) snapshots and Fig. 4(a) foot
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
echo
echo "== 2. walking forward at 0.2 m/s for 10 s"
"$sim" walk --vx 0.2 --duration 10 --out "$out/walk" --log "$out/walk/walk.mcap" || step_rc=1
for strategy in baseline no-avoidance proposed; do
  echo
  echo "== 3. push 80 N toward the stance foot in the double stance before a right swing (T1), strategy $strategy"
  "$sim" push --push-start 2.312 --push-force 80 --seed 101 --strategy "$strategy" --duration 6 --steps \
              --out "$out/push-$strategy" --log "$out/push-$strategy/push.mcap"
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
"$sim" sweep --forces 40:100:20 --directions 0:270:90 --seeds 1 --out "$out/sweep" | tail -n 12
echo
echo "results: $out/ (step/, walk/, push-*/: CSV with <scenario>_columns.csv units, JSON, SVG, steps.csv, MCAP logs);"
echo "figures: $out/figures/ (fig4b_snapshots.svg, fig4a_foot_paths.svg, replay_*.png), $out/sweep/sweep.svg"
echo "open a log: foxglove (File > Open local file: $out/push-proposed/push.mcap) or $sim view $out/push-proposed/push.mcap"
exit $step_rc
