#!/usr/bin/env bash
# Benchmark (not a test): pat-firmware's real-time loop on this machine, against `pat-sim hil --mode realtime`, for
# SECONDS (default 60) each with the MPC on its own thread and inline in the tick, with cyclictest (rt-tests)
# measuring the machine's own wake-up latency at the same priority in the same run. Needs root (SCHED_FIFO).
#   scripts/bench-firmware-rt.sh [build-dir] [seconds]
# Prints, per configuration: wake latency and tick time p50/p99/max, overruns, and cyclictest's min/avg/max.
set -euo pipefail
build=${1:-build}
seconds=${2:-60}
src=$(cd "$(dirname "$0")/.." && pwd)
if ! command -v cyclictest >/dev/null; then
  echo "installing rt-tests (cyclictest)"
  apt-get install -y -qq rt-tests >/dev/null || { apt-get update -qq && apt-get install -y -qq rt-tests >/dev/null; }
fi
work=$(mktemp -d /tmp/pat-rt-bench.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
for mode in thread inline; do
  mpc_thread=true; [ $mode = inline ] && mpc_thread=false
  # Real time: replies must be in within a fraction of the period, as on the robot.
  sed -e "s#/tmp/pat-hil#$work#g" -e "s#^mode = lockstep.*#mode = realtime#" \
      -e "s#^reply_timeout_us = .*#reply_timeout_us = 300#" -e "s#^mpc_thread = .*#mpc_thread = $mpc_thread#" \
      -e "s#^control_cpu = .*#control_cpu = 1#" -e "s#^mpc_cpu = .*#mpc_cpu = 0#" \
      -e "s#^config = .*#config = $src/sim_host/config/pat.cfg#" \
      "$src/firmware/app/config/pat-robot-hil.cfg" > "$work/robot.cfg"
  "$build/sim_host/pat-sim" hil --mode realtime --can "$work/can0" --imu "$work/imu" --operator "$work/operator.sock" \
      --hold-time 2 --duration "$seconds" --timeout 30 > "$work/sim-$mode.out" 2>&1 &
  sim=$!
  for _ in $(seq 100); do [ -e "$work/imu" ] && break; sleep 0.05; done
  "$build/firmware/app/pat-firmware" --config "$work/robot.cfg" > "$work/fw-$mode.out" 2>&1 &
  fw=$!
  cyclictest --mlockall --priority=80 --interval=2000 --affinity=1 --duration="$((seconds + 3))" --quiet \
      > "$work/cyclictest-$mode.out" 2>&1 &
  ct=$!
  wait $sim || true
  kill -TERM $fw; wait $fw || true
  wait $ct || true
  echo "== MPC $mode, $seconds s stepping (pat-sim hil --mode realtime):"
  grep -E "^hil|FELL|fell" "$work/sim-$mode.out" | head -3 | sed 's/^/  /'
  grep -E "^(tick_us|tick_control_us|wake_latency_us|overruns|mpc_requests|mpc_thread|control_thread_allocations|stale_joint_reads):" \
      "$work/fw-$mode.out" | sed 's/^/  pat-firmware /'
  echo "  cyclictest (same priority, same CPU, same run): $(grep -E 'Min:' "$work/cyclictest-$mode.out" | sed 's/.*Min:/Min:/' | tr -s ' ')"
done
