#!/usr/bin/env bash
# The soak (issue 27): the unmodified pat-firmware against `pat-sim hil` in lockstep, as fast as the machine allows,
# stepping in place for SOAK_SECONDS of robot time (default 3600: one hour), with its MCAP log written and one live
# Foxglove client (tools/replay/soak_client.mjs, @foxglove/ws-protocol) connected and subscribed to every channel
# from before STEP to the end. Every figure comes from the firmware's own statistics: pat-ctl status (sampled every
# STATUS_EVERY s of wall time), its final status, its log; the RSS from /proc/<pid>/status.
#   scripts/soak.sh <build-dir> <out-dir>          (make soak; SOAK_SECONDS=120 make soak for a two-minute try)
# Writes into <out-dir>: soak.txt (the figures, also printed), rss.csv, status/*.txt, fw.out, sim.out, client.out,
# client.json, timing.txt, pat-log-info.txt, robot.cfg (rss.csv also has the machine's 1-minute load average);
# with SOAK_PER_MINUTE=1 also timing_per_minute.csv (every minute's tick percentiles: the whole log is read); the
# log itself (fw.mcap) is removed at the end unless KEEP_LOG=1 (an hour is about 1.9 GB).
# Exit 0 when every criterion holds: RSS growth after the warm-up (WARMUP_S of wall time in STEP, default 60) at most
# 1024 KiB, zero late MPC results, zero dropped log records, zero control-thread allocations, no log message lost,
# the live client connected throughout with every message valid; tick p99 of the first and the last minute of STEP
# is reported (not judged: on a shared machine it is indicative). SOAK_CHECK_RSS=0 reports the RSS but does not judge
# it (a sanitizer build: ASan's quarantine keeps freed memory, test/hil/soak_short.sh).
set -uo pipefail
build=${1:?usage: soak.sh <build-dir> <out-dir>} out=${2:?usage: soak.sh <build-dir> <out-dir>}
src=$(cd "$(dirname "$0")/.." && pwd)
seconds=${SOAK_SECONDS:-3600}
pace=${SOAK_PACE:-1}
hold=${SOAK_HOLD:-10}
warmup=${WARMUP_S:-60}
check_rss=${SOAK_CHECK_RSS:-1}
status_every=${STATUS_EVERY:-60}
fw=$build/firmware/app/pat-firmware sim=$build/sim_host/pat-sim ctl=$build/firmware/app/pat-ctl
patlog=$build/tools/pat_log/pat-log
for b in "$fw" "$sim" "$ctl" "$patlog"; do [ -x "$b" ] || { echo "soak: $b not built (make soak builds it)"; exit 2; }; done
command -v node > /dev/null || { echo "soak: node not found (scripts/install-deps.sh installs it)"; exit 2; }
[ -d "$src/tools/replay/node_modules/@foxglove/ws-protocol" ] || { echo "soak: npm ci in tools/replay first (the build does)"; exit 2; }
mkdir -p "$out/status"
out=$(cd "$out" && pwd)
rm -f "$out"/status/*.txt "$out/rss.csv"
run=$(mktemp -d /tmp/pat-soak.XXXXXX)  # sockets and the pseudo-terminal (short paths)
fw_pid="" sim_pid="" client_pid=""
cleanup() {
  for p in $client_pid $fw_pid $sim_pid; do kill -TERM "$p" 2>/dev/null; done
  rm -rf "$run"
}
trap cleanup EXIT
say() { echo "soak: $*"; }
fail() { echo "soak: FAIL: $*"; exit 1; }

# The shipped HIL robot configuration with this run's paths, a free mocap port, the live view on a port the kernel
# picks (printed by pat-firmware) and the log in MCAP.
port=$(( 20000 + ($$ % 20000) ))
sed -e "s#/tmp/pat-hil#$run#g" -e "/^\[mocap\]/,/^\[/ s#^port = .*#port = $port#" \
    -e "/^\[live\]/,/^\[/ s#^port = .*#port = 0#" -e "s#^path = .*pat-firmware.csv#path = $out/fw.mcap#" \
    -e "s#^config = .*#config = $src/sim_host/config/pat.cfg#" \
    "$src/firmware/app/config/pat-robot-hil.cfg" > "$out/robot.cfg"
grep -q "^path = $out/fw.mcap" "$out/robot.cfg" || fail "could not set log.path"
rates=$(sed -n '/^\[live\]/,/^\[/ s#^rate\.\([a-z_]*\) = \([0-9.]*\).*#\1=\2#p' "$out/robot.cfg" |
        sed -e 's#^controller_status=#controller/status=#' -e 's#^#/#' | paste -sd, -)

say "$(date -u +%FT%TZ): $seconds s of stepping in place (robot time), lockstep paced at ${pace}x real time (0: unpaced), $hold s of HOLD first; $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
wall_start=$(date +%s)
rev=$(git -C "$src" describe --always --dirty 2>/dev/null || echo unknown)
"$sim" hil --can "$run/can0" --imu "$run/imu" --mocap-port "$port" --operator "$run/operator.sock" \
       --duration "$seconds" --pace "$pace" --hold-time "$hold" --timeout 60 > "$out/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 200); do [ -e "$run/imu" ] && break; sleep 0.05; done
"$fw" --config "$out/robot.cfg" > "$out/fw.out" 2>&1 &
fw_pid=$!
for _ in $(seq 200); do grep -q "live view .* on ws://" "$out/fw.out" && break; sleep 0.05; done
live=$(sed -n 's#^pat-firmware: live view .* on \(ws://[0-9.]*:[0-9]*\),.*#\1#p' "$out/fw.out")
[ -n "$live" ] || fail "pat-firmware printed no live view address: $(tail -n 5 "$out/fw.out")"
node "$src/tools/replay/soak_client.mjs" "$live" --rates "$rates" --out "$out/client.json" > "$out/client.out" 2>&1 &
client_pid=$!
say "pat-firmware $fw_pid, live view $live, client $client_pid (rates $rates)"

rss_kb() { sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$fw_pid/status" 2>/dev/null; }
echo "wall_s,tick,state,rss_kb,load1" > "$out/rss.csv"
step_wall="" last_status=0 n=0
while kill -0 "$sim_pid" 2>/dev/null; do
  now=$(( $(date +%s) - wall_start ))
  st=$("$ctl" --socket "$run/operator.sock" --timeout 1000 status 2>/dev/null)
  tick=$(echo "$st" | sed -n 's/^tick: //p'); state=$(echo "$st" | sed -n 's/^state: //p')
  echo "$now,${tick:-},${state:-},$(rss_kb),$(cut -d' ' -f1 /proc/loadavg)" >> "$out/rss.csv"
  [ "$state" = STEP ] && [ -z "$step_wall" ] && step_wall=$now
  if [ $(( now - last_status )) -ge "$status_every" ] || [ "$n" -eq 0 ]; then
    printf '%s' "$st" > "$out/status/$(printf '%05d' "$now").txt"; last_status=$now; n=$((n + 1))
  fi
  sleep 2
done
wait "$sim_pid"; sim_rc=$?; sim_pid=""
wall_end=$(date +%s)
final_rss=$(rss_kb)
echo "$(( wall_end - wall_start )),,end,$final_rss,$(cut -d' ' -f1 /proc/loadavg)" >> "$out/rss.csv"
"$ctl" --socket "$run/operator.sock" status > "$out/status/final.txt" 2>&1
kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
wait "$client_pid"; client_rc=$?; client_pid=""

# ---- the figures
final=$out/status/final.txt
get() { sed -n "s/^$1: //p" "$final" | head -n 1; }
step_tick=$(sed -n 's/^lifecycle: tick \([0-9]*\): HOLD -> STEP.*/\1/p' "$out/fw.out" | head -n 1)
end_tick=$(sed -n 's/^lifecycle: tick \([0-9]*\): STEP -> .*/\1/p' "$out/fw.out" | head -n 1)
end_line=$(grep -m 1 "^lifecycle: tick [0-9]*: STEP -> " "$out/fw.out")
[ -n "$step_tick" ] && [ -n "$end_tick" ] || fail "no STEP in the firmware's lifecycle: $(grep lifecycle: "$out/fw.out")"
# RSS after the warm-up: the first sample WARMUP_S of wall time after STEP began; the end: the last sample in STEP.
warm_rss=$(awk -F, -v t=$(( ${step_wall:-0} + warmup )) 'NR > 1 && $3 == "STEP" && $1 >= t { print $4; exit }' "$out/rss.csv")
end_rss=$(awk -F, 'NR > 1 && $3 == "STEP" { r = $4 } END { print r }' "$out/rss.csv")
start_rss=$(awk -F, 'NR > 1 && $3 == "STEP" { print $4; exit }' "$out/rss.csv")
max_rss=$(awk -F, 'NR > 1 && $3 == "STEP" && $4 > m { m = $4 } END { print m }' "$out/rss.csv")
[ -n "$warm_rss" ] || warm_rss=$start_rss
# The samples come with `pat-ctl status`: none in STEP means the firmware did not answer, not that nothing grew.
step_samples=$(awk -F, 'NR > 1 && $3 == "STEP" && $4 != ""' "$out/rss.csv" | wc -l)
growth=none
[ "$step_samples" -ge 2 ] && growth=$(( end_rss - warm_rss ))
node "$src/tools/replay/soak_timing.mjs" "$out/fw.mcap" "$step_tick" "$end_tick" 60 \
  ${SOAK_PER_MINUTE:+--per-minute "$out/timing_per_minute.csv"} > "$out/timing.txt" 2>&1 ||
  fail "soak_timing: $(cat "$out/timing.txt")"
"$patlog" info "$out/fw.mcap" > "$out/pat-log-info.txt" 2>&1 || fail "pat-log info: $(cat "$out/pat-log-info.txt")"
log_bytes=$(stat -c %s "$out/fw.mcap")
robot_s=$(awk -v a="$step_tick" -v b="$end_tick" 'BEGIN { printf "%.1f", (b - a) * 0.002 }')
total_robot_s=$(get time_s)
live_line=$(grep "^live: listening" "$final")
client_line=$(grep "^live_client " "$final" | head -n 1)
live_dropped=$(echo "$live_line" | sed -n 's/.* dropped \([0-9]*\);.*/\1/p')
closed_line=$(grep "^live_closed " "$out/fw.out" | tail -n 1)
first_s=$(sed -n 's/^soak_client: first message at robot time \([0-9.]*\) s$/\1/p' "$out/client.out")

{
  echo "soak: $(date -u -d @"$wall_start" +%FT%TZ) .. $(date -u -d @"$wall_end" +%FT%TZ), $(( wall_end - wall_start )) s of wall time; $(nproc) CPUs"
  echo "soak: source: $rev; machine: $(nproc) CPUs, shared with other work (not a real-time kernel: $(uname -r))"
  echo "soak: command: SOAK_SECONDS=$seconds SOAK_PACE=$pace SOAK_HOLD=$hold scripts/soak.sh $build $out"
  echo "soak: STEP ticks $step_tick..$end_tick ($robot_s s of robot time stepping; $total_robot_s s in all); $end_line"
  echo "soak: pat-sim hil exit $sim_rc: $(grep -m 1 '^hil (lockstep)' "$out/sim.out")"
  echo "soak: pat-firmware exit $fw_rc after SIGTERM"
  echo "soak: RSS of pat-firmware (KiB): STEP start $start_rss, after ${warmup} s warm-up $warm_rss, end $end_rss, max $max_rss; growth after warm-up $growth KiB ($step_samples samples in STEP)"
  echo "soak: mpc_requests: $(get mpc_requests)"
  echo "soak: log_records: $(get log_records)"
  echo "soak: control_thread_allocations: $(get control_thread_allocations)"
  echo "soak: overruns: $(get overruns)"
  echo "soak: tick_us (whole run): $(get tick_us)"
  sed 's/^/soak: tick timing, /' "$out/timing.txt"
  echo "soak: log_file (pat-firmware's final status): $(sed -n 's/^log_file: //p' "$out/fw.out" | tail -n 1); $log_bytes bytes, $(awk -v b="$log_bytes" -v s="$total_robot_s" 'BEGIN { printf "%.3f", b / s / 1e6 }') MB per second of robot time"
  echo "soak: pat-log info: $(grep -E '^(state|chunks|records):' "$out/pat-log-info.txt" | tr '\n' ' ')"
  echo "soak: $live_line"
  echo "soak: $client_line"
  [ -n "$closed_line" ] && echo "soak: $closed_line"
  echo "soak: client: $(tail -n 1 "$out/client.out")"
} | tee "$out/soak.txt"

ok=1
check() { if eval "$1"; then echo "soak: ok: $2"; else echo "soak: FAIL: $2"; ok=0; fi; } 2>/dev/null
{
  check '[ "$sim_rc" -eq 0 ]' "the robot stepped to the end (pat-sim hil exit 0)"
  check '[ "$fw_rc" -eq 0 ]' "pat-firmware exited 0 after SIGTERM"
  check 'echo "$end_line" | grep -q "STEP -> STOP (operator: stop)"' "STEP ended with the operator's stop"
  if [ "$check_rss" = 1 ]; then
    check '[ "$step_samples" -ge 2 ] && [ "$growth" -le 1024 ]' "RSS growth after the warm-up $growth KiB <= 1024 KiB ($step_samples samples in STEP, at least 2)"
  else
    echo "soak: not checked: RSS growth (SOAK_CHECK_RSS=0: $growth KiB reported only)"
  fi
  check 'get mpc_requests | grep -q "^[1-9][0-9]* (late 0)$"' "zero late MPC results"
  check 'get log_records | grep -q "(dropped 0)$"' "zero dropped log records"
  check '[ "$(get control_thread_allocations)" = 0 ]' "zero control-thread allocations"
  check 'get log_file | grep -q "lost 0)$"' "no log message lost"
  check 'grep -q "^state: complete, indexed" "$out/pat-log-info.txt"' "the log is complete and indexed"
  check '[ "$client_rc" -eq 0 ] && tail -n 1 "$out/client.out" | grep -q "OK: .* 0 invalid"' "the live client: every message valid"
  check 'echo "$live_line" | grep -q "connections 1, refused 0, disconnected 0"' "one live client, connected to the end"
  check 'awk -v f="$first_s" -v s="$step_tick" '"'"'BEGIN { exit !(f != "" && f < s * 0.002) }'"'"'' "the live client received messages before STEP (from robot time $first_s s; STEP at $(awk -v s="$step_tick" 'BEGIN { print s * 0.002 }') s)"
} | tee -a "$out/soak.txt"
[ "${KEEP_LOG:-0}" = 1 ] || rm -f "$out/fw.mcap"
grep -q "soak: FAIL" "$out/soak.txt" && exit 1
exit 0
