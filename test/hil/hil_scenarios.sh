#!/usr/bin/env bash
# Hardware-in-the-loop tests: the unmodified pat-firmware binary against `pat-sim hil` over the robot's transports
# (CAN frames on a UNIX SOCK_SEQPACKET socket, MIP IMU bytes on a pseudo-terminal, mocap UDP), in lockstep (overrun:
# in real time).
#   hil_scenarios.sh <build-dir> <source-dir> <scenario>
# scenarios: stepping | push-baseline | push-proposed | push-no-avoidance | missing-motor | sigterm |
#            stale-motor | stale-imu | stale-mocap | bad-frames | late-replies | imu-checksum | imu-frozen |
#            mocap-nan | config-errors | mcap-log | mcap-log-full-disk | all-motors-silent | motor-error-code | bus-off | can-closed |
#            joint-full-scale | imu-nan | encoder-slip | torque-limit | imu-accel-bias | overrun | bus-off-retry |
#            can-closed-sigterm | joint-velocity-implausible | walk-commands | walk-course | gamepad-course | gamepad-release |
#            gamepad-unplug | gamepad-silent | gamepad-garbage | gamepad-loss-damp | live-view | simulator-killed
# Each scenario prints what it checks and exits non-zero on the first failed check.
set -uo pipefail
build=$1 src=$2 scenario=$3
fw=$build/firmware/app/pat-firmware
sim=$build/sim_host/pat-sim
ctl=$build/firmware/app/pat-ctl
work=$(mktemp -d /tmp/pat-hil-test.XXXXXX)
fw_pid=""
cleanup() {
  [ -n "${sampler_pid:-}" ] && kill "$sampler_pid" 2>/dev/null && wait "$sampler_pid" 2>/dev/null
  [ -n "$fw_pid" ] && kill -KILL "$fw_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- pat-firmware output:"; cat "$work/fw.out" 2>/dev/null | tail -n 40; echo "--- pat-sim hil output:"; cat "$work/sim.out" 2>/dev/null; exit 1; }
check() { echo "ok: $*"; }

# The robot configuration that ships for HIL, with this test's own folder, mocap port and timeouts.
port=$(( 20000 + ($$ % 20000) ))
make_configs() {  # $1: lockstep timeout (ms); $2: controller configuration file
  sed -e "s#/tmp/pat-hil#$work#g" -e "s#^port = .*#port = $port#" \
      -e "s#^lockstep_timeout_ms = .*#lockstep_timeout_ms = $1#" \
      -e "s#^config = .*#config = $2#" "$src/firmware/app/config/pat-robot-hil.cfg" > "$work/robot.cfg"
}
controller_variant() {  # $1: strategy -> a copy of the shipped pat.cfg with the strategy's region and collision RMPs
  local out=$work/pat-$1.cfg
  case $1 in
    baseline) sed -e 's/^region = [a-z]*/region = conservative/' "$src/sim_host/config/pat.cfg" > "$out" ;;
    proposed) sed -e 's/^region = [a-z]*/region = extended/' "$src/sim_host/config/pat.cfg" > "$out" ;;
    no-avoidance) sed -e 's/^region = [a-z]*/region = extended/' \
                      -e '/^\[collision\]/,/^\[/ s/^enabled = true/enabled = false/' "$src/sim_host/config/pat.cfg" > "$out" ;;
  esac
  echo "$out"
}
# Starts pat-sim hil (it creates the IMU pseudo-terminal and the CAN socket), then pat-firmware (through fw_wrap, a
# command that execs it, when a scenario sets one).
fw_wrap=()
start() {  # pat-sim hil options...
  "$sim" hil --can "$work/can0" --imu "$work/imu" --mocap-port "$port" --operator "$work/operator.sock" \
         --out "$work/hil" "$@" > "$work/sim.out" 2>&1 &
  sim_pid=$!
  for _ in $(seq 100); do [ -e "$work/imu" ] && break; sleep 0.05; done
  "${fw_wrap[@]}" "$fw" --config "$work/robot.cfg" > "$work/fw.out" 2>&1 &
  fw_pid=$!
}
finish() {  # waits for pat-sim, stops pat-firmware with SIGTERM; sets sim_rc, fw_rc
  wait "$sim_pid"; sim_rc=$?
  kill -TERM "$fw_pid" 2>/dev/null; wait "$fw_pid"; fw_rc=$?; fw_pid=""
}
# A stop of the firmware's own: STEP -> DAMPING with the reason, DAMPING -> OFF with it latched, and the same in the
# firmware's tick log (log.path): the row of the transition's tick is in DAMPING (or already OFF, when the firmware
# had nothing to damp with and went on within the tick).
check_stop() {  # $1: the reason's beginning; $2: the tick log's state at that tick (default DAMPING)
  local line tick state expected=${2:-DAMPING}
  line=$(grep -m 1 "lifecycle: .*STEP -> DAMPING ($1" "$work/fw.out") ||
    fail "no STEP -> DAMPING with reason '$1': $(grep lifecycle: "$work/fw.out" | tail -n 2)"
  grep -q "lifecycle: .*DAMPING -> OFF ($1" "$work/fw.out" || fail "DAMPING did not end in OFF with the reason '$1' kept"
  tick=$(echo "$line" | sed -n 's/^lifecycle: tick \([0-9]*\):.*/\1/p')
  state=$(awk -F, -v t="$tick" '$1 == t { print $3 }' "$work/pat-firmware.csv")
  [ "$state" = "$expected" ] || fail "the firmware's tick log has state '$state' at the fault's tick $tick (expected $expected)"
  check "STEP -> DAMPING -> OFF at tick $tick, reason '$1' latched; the tick log has $expected from that tick"
}
# Polls pat-ctl status until the firmware has retried the off sequence at least 3 times (10 s at most); sets
# status (the last status text) and attempts.
wait_for_safe_off_retries() {
  for _ in $(seq 200); do
    status=$("$ctl" --socket "$work/operator.sock" status 2>&1)
    attempts=$(echo "$status" | sed -n 's/^safe_off: retrying (attempts \([0-9]*\),.*/\1/p')
    [ "${attempts:-0}" -ge 3 ] && return; sleep 0.05
  done
  fail "no retried off sequence in pat-ctl status: $(echo "$status" | grep -E '^(state|safe_off)')"
}
# What the firmware put on the bus after its stop, as the simulator read it back.
check_bus_damped() {  # damping, then one exit-motor-mode frame per motor and nothing after; $1: fewest damping commands (6)
  local line damping least=${1:-6}
  line=$(grep "on the bus after the run" "$work/sim.out")
  damping=$(echo "$line" | sed -n 's/.*damping commands \([0-9]*\),.*/\1/p')
  [ "${damping:-0}" -ge "$least" ] || fail "too few damping commands on the bus (${damping:-none}, expected at least $least): $line"
  grep -q "exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" || fail "motors not switched off: $line"
  check "damping ($damping commands) then one exit-motor-mode frame per motor, nothing after"
}
# The tick of the firmware's STEP entry plus the simulated seconds of the fault time.
fault_tick() {  # $1: fault time (s after the release)
  local step
  step=$(sed -n 's/^lifecycle: tick \([0-9]*\): HOLD -> STEP.*/\1/p' "$work/fw.out")
  echo $(( step + $(awk -v t="$1" 'BEGIN { printf "%d", t / 0.002 + 0.5 }') ))
}

# Compares the true-state columns (q_*) of two run tables row by row, bit for bit (as printed, %.17g).
same_trajectory() {  # in-process.csv hil.csv -> prints rows compared; fails on the first difference
  awk -F, 'FNR == 1 { for (i = 1; i <= NF; ++i) col[FILENAME, $i] = i; if (FILENAME == ARGV[1]) { n = NF; for (i = 1; i <= NF; ++i) name[i] = $i }; next }
           FILENAME == ARGV[1] { a[FNR] = $0; rows = FNR; next }
           FNR == 2 { next }   # the release row (t = 0) has no in-process counterpart
           { r = FNR - 1; if (!(r in a)) next; split(a[r], x, ","); compared++;
             for (i = 1; i <= n; ++i) if (name[i] ~ /^q_/ || name[i] == "t") {
               j = col[ARGV[2], name[i]]; if (j && x[i] != $j) { printf "row %d (t = %s) column %s: %s vs %s\n", r, x[1], name[i], x[i], $j; exit 1 } } }
           END { printf "%d rows compared\n", compared }' "$1" "$2"
}

# --- The walking command and the gamepad (issue 26) ---
# The firmware's tick log by column name: "tick value" per row (`col <name>`), the value at one tick (`at <name> <tick>`).
col() { awk -F, -v name="$1" 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next } NR > 2 && c { print $1, $c }' "$work/pat-firmware.csv"; }
at() { awk -F, -v name="$1" -v t="$2" 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next } NR > 2 && $1 == t { print $c; exit }' "$work/pat-firmware.csv"; }
approx() { awk -v a="$1" -v b="$2" -v tol="${3:-1e-9}" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= tol) }'; }
step_tick() { sed -n 's/^lifecycle: tick \([0-9]*\): HOLD -> STEP.*/\1/p' "$work/fw.out"; }
# The tick of the first `teleop:` line matching $1 (empty if none).
teleop_tick() { grep -m 1 "^teleop: tick [0-9]*: .*$1" "$work/fw.out" | sed -n 's/^teleop: tick \([0-9]*\):.*/\1/p'; }
# Fails unless tick $1 lies within $3 ticks of the STEP tick plus $2 seconds (plus the one tick a command takes).
near_time() {
  local want=$(( $(step_tick) + $(awk -v t="$2" 'BEGIN { printf "%d", t / 0.002 + 0.5 }') + 1 ))
  [ -n "$1" ] && [ $(( $1 - want )) -ge -$3 ] && [ $(( $1 - want )) -le $3 ] || fail "tick '$1' is not within $3 of $want ($2 s after STEP)"
}
# The robot configuration with the pad at $work/pad, and the script in $work/script.txt (from stdin).
pad_configs() {  # extra sed expressions for the robot configuration...
  make_configs 500 "$src/sim_host/config/pat.cfg"
  sed -i -e "s#^device = none .*#device = $work/pad#" "$@" "$work/robot.cfg"
  grep -q "^device = $work/pad$" "$work/robot.cfg" || fail "could not set gamepad.device"
}
# Runs the scenario's script for $1 s, then the checks every walking scenario shares: the firmware exited 0, the
# lifecycle and the MPC as in the stepping test, no allocation on the control thread, no record dropped, and (while
# the controller does not take the walking command) the true state bit-identical to the in-process `pat-sim step`;
# once it does, bit-identical to the in-process `pat-sim walk --profile` of the same commands (pat-ctl's from the
# script, a pad's from the tick log).
walk_run() {  # $1: duration; the remaining arguments go to pat-sim hil
  local duration=$1; shift
  "$sim" step --duration "$duration" --out "$work/inproc" > "$work/inproc.out" 2>&1
  start --duration "$duration" --script "$work/script.txt" --out "$work/hil" "$@"
  wait "$sim_pid"; sim_rc=$?
  # In OFF after the run: a walk is refused, and says why.
  out=$("$ctl" --socket "$work/operator.sock" walk 0.1 0 0 2>&1); walk_off_rc=$?
  kill -TERM "$fw_pid" 2>/dev/null; wait "$fw_pid"; fw_rc=$?; fw_pid=""
  cat "$work/sim.out"
  grep "^teleop:" "$work/fw.out"
  [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM (expected 0)"
  [ "$walk_off_rc" -eq 1 ] && grep -q "^walk: refused: walk is only accepted in STEP$" <<< "$out" ||
    fail "pat-ctl walk in OFF: exit $walk_off_rc: $out"
  check "pat-ctl walk in OFF -> $out (exit 1)"
  grep -q "^control_thread_allocations: 0$" "$work/fw.out" || fail "the control thread allocated after start-up"
  grep -q "^mpc_requests: [1-9][0-9]* (late 0)$" "$work/fw.out" || fail "MPC results late or no MPC"
  grep -q "log_records: [0-9]* (dropped 0)" "$work/fw.out" || fail "log records dropped"
  check "zero heap allocations in the control thread, no late MPC result, no log record dropped"
  grep -q "script: .* -> .*NOT taken\|did not notice\|not taken:" "$work/sim.out" && fail "the firmware did not take a scripted action"
  # The controller's walking lands separately (issue 26): until it takes the command, walking commands must leave the
  # trajectory exactly as stepping in place leaves it. Once it takes it, this compares with the in-process
  # `pat-sim walk` run of the same commands instead (to be connected with the controller's side).
  if grep -q "^walking command: shaped and logged here" "$work/fw.out"; then
    if grep -q "STEP -> STOP (operator: stop)" "$work/fw.out"; then
      same_trajectory "$work/inproc/step.csv" "$work/hil/hil.csv" || fail "the HIL trajectory differs from the in-process run"
      check "true state bit-identical to the in-process pat-sim step run (the controller does not take the command yet)"
    fi
  elif grep -q "STEP -> STOP (operator: stop)" "$work/fw.out"; then
    # The controller takes the command: the same commands as a `pat-sim walk --profile` course. For pat-ctl lines
    # the course comes from the script: a scripted action at t s after STEP reaches the controller on STEP tick +
    # t / 0.002 + 1, as a course's setpoint at t reaches it in process (given after the tick that ends at t, taken on
    # the next): each setpoint half a tick early, so that the time comparison cannot fall on the other side of the
    # tick. `walk ... --for S` ends with a zero setpoint one tick after the S: the controller's shaper targets zero
    # on the first tick past valid_until (the tick it took the command + S). `step` is a zero command. With a pad in
    # the script the course is what the firmware handed the controller, tick by tick (the tick log's cmd_*, printed
    # exactly; their mapped values are checked at their ticks by the scenario): a request first handed on tick k
    # reaches the in-process controller on the same tick when given at (k - STEP tick) x 0.002 - 0.001 s.
    if grep -q " pad " "$work/script.txt"; then
      pad_profile "$(step_tick)" > "$work/profile.csv"
    else
      walk_profile "$work/script.txt" > "$work/profile.csv"
    fi
    "$sim" walk --duration "$duration" --profile "$work/profile.csv" --out "$work/inproc-walk" > "$work/inproc-walk.out" 2>&1
    same_trajectory "$work/inproc-walk/walk.csv" "$work/hil/hil.csv" || fail "the HIL trajectory differs from the in-process pat-sim walk run ($work/profile.csv)"
    check "true state bit-identical to the in-process pat-sim walk --profile run of the same commands ($(( $(wc -l < "$work/profile.csv") - 2 )) setpoints)"
    # Not vacuous: the commands moved the robot (stepping in place stays within a few cm of its start).
    moved=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
                     NR == 2 { x0 = $c["q_px"]; y0 = $c["q_py"] }
                     { d = sqrt(($c["q_px"] - x0) ^ 2 + ($c["q_py"] - y0) ^ 2); if (d > m) m = d }
                     END { printf "%.3f", m }' "$work/inproc-walk/walk.csv")
    awk -v m="$moved" 'BEGIN { exit !(m > 0.15) }' || fail "the walking commands moved the base only $moved m"
    check "the commands walked the robot up to $moved m from its start"
  else
    # The run ended otherwise (the pad's loss damped the robot): a course cannot say that.
    echo "note: the run did not end with the operator's stop; no in-process pat-sim walk comparison"
  fi
}
# The requests the firmware handed its controller after STEP (tick log cmd_*) as a pat-sim walk course: a row at
# each change, at (tick - STEP tick) x 0.002 - 0.001 s (walk_run).
pad_profile() {  # $1: the STEP tick
  awk -F, -v step="$1" 'NR == 2 { for (i = 1; i <= NF; ++i) c[$i] = i; print "time_s,vx_mps,vy_mps,yaw_rate_radps"; print "0,0,0,0"; next }
       NR > 2 && $1 > step { v = $c["cmd_vx"] "," $c["cmd_vy"] "," $c["cmd_wz"]
                             if (v != last) { printf "%.4f,%s\n", ($1 - step) * 0.002 - 0.001, v; last = v } }' "$work/pat-firmware.csv"
}
# The pat-ctl lines of an operator script as a pat-sim walk course (walk_run).
walk_profile() {  # $1: script
  awk 'BEGIN { print "time_s,vx_mps,vy_mps,yaw_rate_radps"; print "0,0,0,0" }
       $2 != "ctl" { next }
       { t = $1 - 0.001 }
       $3 == "step" { printf "%.4f,0,0,0\n", t; next }
       $3 == "walk" { printf "%.4f,%s,%s,%s\n", t, $4, $5, $6;
                      if ($7 == "--for") printf "%.4f,0,0,0\n", $1 + $8 + 0.001 }' "$1"
}
# The common start of the pad scenarios: the stick half forward without the dead-man (nothing), then the dead-man.
pad_preamble() {
  cat <<'SCRIPT'
0.2 pad ABS_Y=-16384
0.4 pad BTN_TL=1
SCRIPT
}
# The pad stopped commanding at tick $1 with the log line $2: the tick log's command is zero from that tick (source
# none), was the pad's the tick before, and the applied command ramps to zero at the acceleration limit; the robot
# stepped to the operator's stop.
check_pad_stop() {  # $1 tick, $2 what, $3 axis (vx, default, or wz), $4 its limit's change per tick (0.001 m/s, 0.002 rad/s)
  local t=$1 what=$2 axis=${3:-vx} per_tick=${4:-0.001} before src cmd applied0 zero
  [ -n "$t" ] || fail "no teleop line '$what'"
  before=$(at cmd_source $(( t - 1 ))); src=$(at cmd_source "$t"); cmd=$(at cmd_$axis "$t")
  [ "$before" = gamepad ] && [ "$src" = none ] && approx "$cmd" 0 0 ||
    fail "tick log around $t: source $before -> $src, cmd_$axis $cmd (expected gamepad -> none, 0)"
  applied0=$(at applied_$axis $(( t - 1 )))
  approx "$applied0" 0 0 && fail "applied $axis was already zero before tick $t: nothing to ramp down"
  zero=$(col applied_$axis | awk -v t="$t" '$1 >= t && $2 + 0 == 0 { print $1; exit }')
  [ -n "$zero" ] || fail "the applied $axis never reached zero after tick $t"
  # At the acceleration limit: about |applied| / (limit x 2 ms) ticks, never fewer.
  awk -v a="$applied0" -v n=$(( zero - t + 1 )) -v s="$per_tick" 'BEGIN { if (a < 0) a = -a; exit !(n >= a / s - 1e-9 && n <= a / s + 2) }' ||
    fail "applied $axis $applied0 at tick $(( t - 1 )) reached zero $(( zero - t + 1 )) ticks later (expected |$applied0| / $per_tick)"
  check "tick $t: $what; the tick log's command zero from that tick (source gamepad -> none), applied $axis $applied0 ramped to 0 in $(( zero - t + 1 )) ticks (the acceleration limit)"
  grep -q "DAMPING" "$work/fw.out" && fail "the firmware stopped: $(grep DAMPING "$work/fw.out" | head -1)"
  grep -q "lifecycle: .*STEP -> STOP (operator: stop)" "$work/fw.out" || fail "no STEP -> STOP by the operator"
  check "stepping in place to the operator's stop (no DAMPING)"
}

case $scenario in
  stepping|push-baseline|push-proposed|push-no-avoidance)
    if [ "$scenario" = stepping ]; then strategy=proposed; else strategy=${scenario#push-}; fi
    make_configs 500 "$(controller_variant "$strategy")"
    if [ "$scenario" = stepping ]; then
      args=(--duration 10)
      "$sim" step --duration 10 --out "$work/inproc" > "$work/inproc.out" 2>&1; inproc_rc=$?
      inproc_csv=$work/inproc/step.csv
    else
      args=(--duration 5.5 --push-force 40 --push-direction 90 --push-start 2.462)
      "$sim" push --strategy "$strategy" --duration 5.5 --push-force 40 --push-direction 90 --push-start 2.462 \
             --out "$work/inproc" > "$work/inproc.out" 2>&1; inproc_rc=$?
      inproc_csv=$work/inproc/push.csv
    fi
    cat "$work/inproc.out"
    start "${args[@]}"; finish
    cat "$work/sim.out"
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM (expected 0)"
    check "pat-firmware exited 0 after SIGTERM"
    for t in "OFF -> CONNECT" "CONNECT -> ENABLE" "ENABLE -> HOLD" "HOLD -> STEP"; do
      grep -q "lifecycle: .*$t" "$work/fw.out" || fail "no lifecycle transition $t"
    done
    # The end: the operator's stop (the robot stepped to the end) or the controller's own safety stop (it fell).
    if grep -q "lifecycle: .*STEP -> DAMPING (controller safety stop" "$work/fw.out"; then
      grep -q "lifecycle: .*DAMPING -> OFF" "$work/fw.out" || fail "DAMPING did not end in OFF"
      check "lifecycle OFF -> CONNECT -> ENABLE -> HOLD -> STEP -> DAMPING (controller safety stop) -> OFF"
    else
      grep -q "lifecycle: .*STEP -> STOP (operator: stop)" "$work/fw.out" || fail "no STEP -> STOP"
      grep -q "lifecycle: .*STOP -> OFF" "$work/fw.out" || fail "STOP did not end in OFF"
      check "lifecycle OFF -> CONNECT -> ENABLE -> HOLD -> STEP -> STOP -> OFF"
    fi
    grep -q "^control_thread_allocations: 0$" "$work/fw.out" || fail "the control thread allocated after start-up"
    check "zero heap allocations in the control thread over the run"
    grep -q "^mpc_requests: [1-9][0-9]* (late 0)$" "$work/fw.out" || fail "MPC results late or no MPC"
    check "every MPC result from the MPC thread arrived in time"
    grep -q "log_records: [0-9]* (dropped 0)" "$work/fw.out" || fail "log records dropped"
    check "no log record dropped"
    same_trajectory "$inproc_csv" "$work/hil/hil.csv" || fail "the HIL trajectory differs from the in-process run"
    check "true state bit-identical to the in-process run of the same seed"
    # Same outcome: the exit codes (0 recovered, 1 fell/collided) and the outcome word.
    hil_rc=$sim_rc
    if [ "$scenario" = stepping ]; then
      [ "$inproc_rc" -eq 0 ] && [ "$hil_rc" -eq 0 ] || fail "stepping: in-process exit $inproc_rc, HIL exit $hil_rc (both must pass)"
      check "stepping in place 10 s passes pat-sim step's criteria (in-process exit 0, HIL exit 0)"
    else
      inproc_word=$(sed -n 's/^push [a-z-]*: \([A-Za-z]*\) .*/\1/p' "$work/inproc.out")
      hil_word=$(sed -n 's/^hil (lockstep): \([A-Za-z ]*\) after.*/\1/p' "$work/sim.out")
      case "$inproc_word/$hil_word" in
        recovered/stepping|FAILED/FELL|collided/COLLIDED|FAILED/FIRMWARE\ STOPPED) ;;
        *) fail "outcomes differ: in-process '$inproc_word', HIL '$hil_word'" ;;
      esac
      check "same outcome: in-process '$inproc_word', HIL '$hil_word'"
      inproc_fall=$(grep -o "fell (base below 0.25 m) at [0-9.]* s" "$work/inproc.out")
      hil_fall=$(grep -o "fell (base below 0.25 m) at [0-9.]* s" "$work/sim.out")
      [ "$inproc_fall" = "$hil_fall" ] || fail "fall times differ: '$inproc_fall' vs '$hil_fall'"
      [ -z "$inproc_fall" ] || check "same fall: $hil_fall"
    fi
    "$ctl" --socket "$work/operator.sock" status > /dev/null 2>&1 && fail "pat-ctl reached a firmware that exited"
    check "pat-ctl reports an unreachable firmware (exit non-zero)"
    ;;
  mcap-log)
    # log.path ending in .mcap: pat-firmware's non-real-time thread writes MCAP; @mcap/core must read it back.
    make_configs 500 "$src/sim_host/config/pat.cfg"
    sed -i -e "s#^path = .*pat-firmware.csv#path = $work/fw.mcap#" "$work/robot.cfg"
    grep -q "^path = $work/fw.mcap" "$work/robot.cfg" || fail "could not set log.path in the robot configuration"
    start --duration 2; finish
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc"
    command -v node > /dev/null || fail "node not found: scripts/install-deps.sh installs it"
    node "$src/tools/replay/check_mcap.mjs" "$work/fw.mcap" --same-counts --min-count 1000 \
      --expect "/tf=foxglove.FrameTransforms:*,/joint_states=rmpwbc.JointStates:*,/sensors=rmpwbc.SensorFrame:*,/base_state=rmpwbc.BaseState:*,/controller/status=rmpwbc.ControllerStatus:*,/timing=rmpwbc.Timing:*,/lifecycle=rmpwbc.Lifecycle:*" ||
      fail "the firmware's MCAP log did not read back"
    check "pat-firmware's MCAP log read back by @mcap/core: 7 channels, one message each per tick, at least 2 s of STEP"
    info=$("$build/tools/pat_log/pat-log" info "$work/fw.mcap") || fail "pat-log info: $info"
    grep -q "^state: complete, indexed" <<< "$info" && grep -q "^chunks: [0-9]*, [0-9]* zstd$" <<< "$info" ||
      fail "pat-log info: $info"
    grep -q "^log_file: closed (messages [1-9][0-9]*, chunks [1-9][0-9]*, bytes [1-9][0-9]*, lost 0)$" "$work/fw.out" ||
      fail "the final status does not report the closed log: $(grep '^log_' "$work/fw.out")"
    check "chunked, zstd-compressed and indexed: $(echo "$info" | grep -E '^(chunks|records):' | tr '\n' ' ')"
    ;;
  mcap-log-full-disk)
    # The disk fills under the firmware's MCAP log (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG): the log
    # stops with a reported error and a count of what it lost, the control loop runs on untouched, and what
    # reached the disk recovers.
    make_configs 500 "$src/sim_host/config/pat.cfg"
    sed -i -e "s#^path = .*pat-firmware.csv#path = $work/fw.mcap#" "$work/robot.cfg"
    grep -q "^path = $work/fw.mcap" "$work/robot.cfg" || fail "could not set log.path in the robot configuration"
    fw_wrap=(bash -c 'trap "" XFSZ; ulimit -f 400; exec "$0" "$@"')
    # Unpaced, the lockstep loop runs as fast as it can and the log writer must keep up with it. Under a sanitizer
    # (RMPWBC_SANITIZER_BUILD) with another test on the two cores it falls more than the ring's 1,024 records behind
    # before the disk is full (the operator's answers no longer hold the simulator while it catches up), so there the
    # run is paced at half the robot's real time: "no record dropped" is judged at a pace the robot could run at.
    pace=()
    [ -n "${RMPWBC_SANITIZER_BUILD:-}" ] && pace=(--pace 0.5)
    start --duration 6 "${pace[@]}"
    for _ in $(seq 400); do grep -q "^pat-firmware: log stopped" "$work/fw.out" && break; sleep 0.05; done
    live=$("$ctl" --socket "$work/operator.sock" status 2>&1) || fail "pat-ctl status: $live"
    grep -q "^log_file: stopped (messages [1-9][0-9]*, chunks [1-9][0-9]*, bytes [0-9]*, lost [1-9][0-9]*)$" <<< "$live" &&
      grep -q "^log_error: mcap $work/fw.mcap: write failed: File too large" <<< "$live" ||
      fail "pat-ctl status during the run does not show the stopped log: $(echo "$live" | grep -E '^(state|log_)')"
    check "pat-ctl status during the run: $(echo "$live" | grep -E '^(state|log_file):' | tr '\n' ' ')"
    finish
    cat "$work/sim.out"
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM (expected 0)"
    [ "$sim_rc" -eq 0 ] || fail "the robot did not step to the end with its log stopped (pat-sim hil exit $sim_rc)"
    check "the robot stepped to the end, pat-firmware exited 0 after SIGTERM"
    grep -q "^pat-firmware: log stopped: mcap $work/fw.mcap: write failed: File too large (logging stopped); the control loop goes on$" \
      "$work/fw.out" || fail "no report of the stopped log: $(grep -i 'log' "$work/fw.out" | head -n 5)"
    check "reported: $(grep '^pat-firmware: log stopped' "$work/fw.out")"
    status=$(grep "^log_file: stopped" "$work/fw.out") || fail "the final status does not say the log stopped: $(grep '^log_' "$work/fw.out")"
    lost=$(echo "$status" | sed -n 's/.*lost \([0-9]*\))$/\1/p')
    in_file=$(echo "$status" | sed -n 's/.*(messages \([0-9]*\),.*/\1/p')
    [ "${lost:-0}" -gt 1000 ] && [ "${in_file:-0}" -gt 0 ] || fail "the status counts no loss: $status"
    grep -q "^log_error: mcap $work/fw.mcap: write failed: File too large" "$work/fw.out" || fail "no log_error in the status"
    check "final status: $status"
    grep -q "^control_thread_allocations: 0$" "$work/fw.out" || fail "the control thread allocated after start-up"
    grep -q "log_records: [0-9]* (dropped 0)" "$work/fw.out" || fail "log records dropped from the ring"
    check "the control thread did not notice: zero allocations, no record dropped from the ring"
    size=$(stat -c %s "$work/fw.mcap"); [ "$size" -le 409600 ] || fail "the log grew past the limit: $size bytes"
    "$build/tools/pat_log/pat-log" recover "$work/fw.mcap" "$work/recovered.mcap" > "$work/recover.out" 2>&1 ||
      fail "pat-log recover: $(cat "$work/recover.out")"
    grep -q "wrote $work/recovered.mcap: $in_file messages" "$work/recover.out" ||
      fail "the recovered log does not hold the $in_file messages in the file: $(cat "$work/recover.out")"
    node "$src/tools/replay/check_mcap.mjs" "$work/recovered.mcap" --min-count 100 \
      --expect "/tf=foxglove.FrameTransforms:*,/joint_states=rmpwbc.JointStates:*,/sensors=rmpwbc.SensorFrame:*,/base_state=rmpwbc.BaseState:*,/controller/status=rmpwbc.ControllerStatus:*,/timing=rmpwbc.Timing:*,/lifecycle=rmpwbc.Lifecycle:*" ||
      fail "the recovered log did not read back"
    check "pat-log recover: the $in_file messages on the disk read back by @mcap/core ($size bytes written before the disk was full)"
    ;;
  missing-motor)
    make_configs 500 "$src/sim_host/config/pat.cfg"
    start --duration 2 --absent-motor 3 --timeout 10; finish
    cat "$work/sim.out"
    grep -q "lifecycle: .*CONNECT -> OFF (motors did not answer: 3 (left_knee))" "$work/fw.out" || fail "CONNECT did not stop naming motor 3"
    check "start-up stops at CONNECT naming the missing motor: 3 (left_knee)"
    grep -q "ENABLE" "$work/fw.out" && fail "the firmware enabled motors with one missing"
    check "no motor was enabled"
    ;;
  sigterm)
    make_configs 500 "$src/sim_host/config/pat.cfg"
    start --duration 60
    for _ in $(seq 600); do grep -q "HOLD -> STEP" "$work/fw.out" && break; sleep 0.05; done
    grep -q "HOLD -> STEP" "$work/fw.out" || fail "never reached STEP"
    sleep 1
    kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
    wait "$sim_pid"
    cat "$work/sim.out"
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM"
    grep -q "STEP -> STOP (signal: shutting down)" "$work/fw.out" || fail "SIGTERM did not lead STEP to STOP"
    grep -q "STOP -> OFF" "$work/fw.out" || fail "STOP did not end in OFF"
    check "SIGTERM in STEP: STEP -> STOP -> OFF, exit 0"
    check_bus_damped 400  # about 1 s x 500 Hz x 6 motors of damping
    ;;
  stale-motor|stale-imu|stale-mocap)
    make_configs 100 "$src/sim_host/config/pat.cfg"
    case $scenario in
      stale-motor) fault=motor:3@1.0; reason="motor 3 (left_knee) stopped answering" ;;
      stale-imu) fault=imu@1.0; reason="IMU stale" ;;
      stale-mocap) fault=mocap@1.0; reason="motion capture stale" ;;
    esac
    start --duration 3 --fault "$fault"; finish
    cat "$work/sim.out"
    grep -q "lifecycle: .*STEP -> DAMPING ($reason" "$work/fw.out" || fail "no STEP -> DAMPING with reason '$reason'"
    grep -q "lifecycle: .*DAMPING -> OFF ($reason" "$work/fw.out" || fail "DAMPING did not end in OFF with the reason kept"
    check "$fault: STEP -> DAMPING -> OFF, reason '$reason' latched"
    line=$(grep "on the bus after the run" "$work/sim.out")
    grep -q "exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" || fail "motors not switched off: $line"
    check "damping then one exit-motor-mode frame per motor: $line"
    ;;
  bad-frames|late-replies)
    # Degrading faults on the bus: the firmware keeps stepping (no stop of its own) to the operator's stop, and
    # its own counters show what it saw.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    case $scenario in
      bad-frames) fault=frames:3@1.0 ;;
      late-replies) fault=late:3@1.0 ;;
    esac
    start --duration 3 --fault "$fault"; finish
    cat "$work/sim.out"
    grep -q "DAMPING" "$work/fw.out" && fail "$fault: the firmware stopped: $(grep DAMPING "$work/fw.out" | head -1)"
    grep -q "lifecycle: .*STEP -> STOP (operator: stop)" "$work/fw.out" || fail "no STEP -> STOP by the operator"
    grep -q "lifecycle: .*STOP -> OFF" "$work/fw.out" || fail "STOP did not end in OFF"
    check "$fault: kept stepping to the operator's stop, STEP -> STOP -> OFF"
    count() { sed -n "s/^$1: \([0-9]*\).*/\1/p" "$work/fw.out" | tail -n 1; }
    if [ "$scenario" = bad-frames ]; then
      malformed=$(count malformed_frames); unknown=$(count unknown_id_frames)
      # From 1.0 s to at least the 3.0 s stop: 1000 periods, each with one short frame and two unknown ids.
      [ "${malformed:-0}" -ge 1000 ] && [ "${unknown:-0}" -ge 2000 ] || fail "counters: malformed $malformed, unknown id $unknown"
      check "pat-firmware counted them: malformed_frames $malformed, unknown_id_frames $unknown"
    else
      stale=$(count stale_joint_reads)
      [ "${stale:-0}" -ge 400 ] || fail "stale_joint_reads $stale (expected about one per second tick)"
      check "pat-firmware counted the late ticks: stale_joint_reads $stale"
    fi
    line=$(grep "on the bus after the run" "$work/sim.out")
    grep -q "exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" || fail "motors not switched off: $line"
    check "then damping and one exit-motor-mode frame per motor: $line"
    ;;
  imu-checksum|imu-frozen|mocap-nan)
    make_configs 100 "$src/sim_host/config/pat.cfg"
    case $scenario in
      imu-checksum) reason="IMU stale" ;;         # every packet rejected: no valid sample
      imu-frozen) reason="controller safety stop: sensor fault" ;;  # accepted, flagged frozen by the monitor
      mocap-nan) reason="motion capture stale" ;; # non-finite datagrams rejected
    esac
    start --duration 3 --fault "$scenario@1.0"; finish
    cat "$work/sim.out"
    grep -q "lifecycle: .*STEP -> DAMPING ($reason" "$work/fw.out" || fail "no STEP -> DAMPING with reason '$reason': $(grep lifecycle: "$work/fw.out" | tail -n 2)"
    grep -q "lifecycle: .*DAMPING -> OFF ($reason" "$work/fw.out" || fail "DAMPING did not end in OFF with the reason kept"
    check "$scenario@1.0: STEP -> DAMPING -> OFF, reason '$reason' latched"
    case $scenario in
      imu-checksum) rejected=$(sed -n 's/^imu_packets: [0-9]* (rejected \([0-9]*\))/\1/p' "$work/fw.out" | tail -n 1)
        [ "${rejected:-0}" -ge 1 ] || fail "no IMU packet counted as rejected"
        check "pat-firmware rejected $rejected IMU packets" ;;
      mocap-nan) rejected=$(sed -n 's/^mocap_packets: [0-9]* (rejected \([0-9]*\),.*/\1/p' "$work/fw.out" | tail -n 1)
        [ "${rejected:-0}" -ge 1 ] || fail "no mocap packet counted as rejected"
        check "pat-firmware rejected $rejected mocap packets" ;;
    esac
    line=$(grep "on the bus after the run" "$work/sim.out")
    grep -q "exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" || fail "motors not switched off: $line"
    check "damping then one exit-motor-mode frame per motor: $line"
    ;;
  all-motors-silent|motor-error-code|bus-off|joint-full-scale|imu-nan|encoder-slip|torque-limit|joint-velocity-implausible)
    # Faults the firmware must stop for, injected at 1.5 s: in the left swing of the shipped gait (1.439-1.685 s),
    # the phase the in-process table's rows are injected in.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    case $scenario in
      all-motors-silent) fault=motors; reason="motor 1 (left_abduction) stopped answering" ;;  # the first joint
      motor-error-code) fault=error-code:3; reason="motor 3 (left_knee) reported error code 3" ;;
      bus-off) fault=bus-off; reason="bus error" ;;
      joint-full-scale) fault=full-scale:2; reason="controller safety stop: joint position limit" ;;
      imu-nan) fault=imu-nan; reason="IMU stale" ;;  # the parser rejects the packet: no valid sample
      encoder-slip) fault=encoder-slip:3; reason="controller safety stop: joint position limit" ;;
      torque-limit) fault=torque-limit:2; reason="controller safety stop: sustained torque saturation" ;;
      # Motor 1, the left abduction's AK60-6: its velocity field at full scale decodes to 50 rad/s, inside the
      # joint's 67.5 rad/s limit, and the joint does not move accordingly: the sensor monitor's check trips.
      joint-velocity-implausible) fault=velocity-full-scale:1; reason="controller safety stop: sensor fault" ;;
    esac
    start --duration 3 --fault "$fault@1.5"; finish
    cat "$work/sim.out"
    check_stop "$reason"
    count() { sed -n "s/^$1: \([0-9]*\).*/\1/p" "$work/fw.out" | tail -n 1; }
    case $scenario in
      bus-off)
        # The firmware does not damp on a failed bus (it cannot command): it sends the off sequence (zero torque,
        # exit motor mode) to every motor at once and, this bus being back at once, goes OFF on the next tick,
        # when every motor has answered it (Hil.bus-off-retry: a bus that stays off).
        grep -q "lifecycle: .*DAMPING -> OFF (bus error; all 6 motors confirmed off after 1 attempt)" "$work/fw.out" ||
          fail "no 'confirmed off after 1 attempt': $(grep lifecycle: "$work/fw.out" | tail -n 1)"
        check "DAMPING -> OFF (bus error; all 6 motors confirmed off after 1 attempt)"
        errors=$(count transport_errors)
        [ "${errors:-0}" -ge 1 ] || fail "no transport error counted"
        # fault_flags (column 4) of the fault tick's row: kFaultBusError (0x40) from the error frame (the next
        # tick's read, with the bus back, clears it: the flag says what this tick saw, the lifecycle latches it).
        tick=$(sed -n 's/^lifecycle: tick \([0-9]*\): STEP -> DAMPING.*/\1/p' "$work/fw.out")
        flags=$(awk -F, -v t="$tick" '$1 == t { print $4 + 0 }' "$work/pat-firmware.csv")
        [ $(( flags & 64 )) -ne 0 ] || fail "the tick log's fault_flags $flags lack the bus error bit 0x40"
        line=$(grep "on the bus after the run" "$work/sim.out")
        # (the count starts at `step`: "other" holds the stepping commands before the fault)
        grep -q "damping commands 0, zero-torque 6, other [0-9]*; exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" ||
          fail "not zero torque then one exit-motor-mode frame per motor: $line"
        check "transport_errors $errors, tick log fault_flags $flags (bus error); then zero torque and one exit-motor-mode frame per motor, nothing after" ;;
      *) check_bus_damped ;;
    esac
    case $scenario in
      joint-full-scale)
        # Column q1 (left hip) of the tick log: the full-scale position code decodes to +12.5 rad.
        q=$(awk -F, 'NR > 2 && $3 == "DAMPING" { print $9; exit }' "$work/pat-firmware.csv")
        [ "$q" = 12.5 ] || fail "the tick log's left hip position at the stop is '$q' (expected 12.5)"
        check "the firmware decoded the full-scale reply as left hip q = $q rad (URDF limit 1.8 rad)" ;;
      encoder-slip)
        q=$(awk -F, 'NR > 2 && $3 == "DAMPING" { print $10; exit }' "$work/pat-firmware.csv")
        awk -v q="$q" 'BEGIN { exit !(q > 2.65) }' || fail "the tick log's left knee position at the stop is '$q'"
        check "the firmware read the slipped left knee at q = $q rad (URDF limit 2.6 + 0.05 rad)" ;;
      torque-limit)
        # Sustained: the supervisor tolerates 100 saturated ticks (0.2 s), so the stop comes 101 ticks after it.
        stop=$(sed -n 's/^lifecycle: tick \([0-9]*\): STEP -> DAMPING.*/\1/p' "$work/fw.out")
        delay=$(( stop - $(fault_tick 1.5) ))
        [ "$delay" -ge 99 ] && [ "$delay" -le 104 ] || fail "stopped $delay ticks after the fault (expected 101 +- 2)"
        check "stopped $delay ticks (2 ms each) after the torque reached its limit: after the 0.2 s tolerance" ;;
      joint-velocity-implausible)
        # Column qd0 (left abduction velocity) and fault_flags of the tick log's first DAMPING row: the decoded
        # 50 rad/s, the saturation flag 0x200 and the implausibility flag 0x400. The stop comes after the sensor
        # monitor's 10 ms window (5 ticks) and the supervisor's sensor-fault tolerance (5 ticks more).
        row=$(awk -F, 'NR > 2 && $3 == "DAMPING" { print $14, $4; exit }' "$work/pat-firmware.csv")
        qd=${row% *}; flags=${row#* }
        [ "$qd" = 50 ] || fail "the tick log's left abduction velocity at the stop is '$qd' (expected 50)"
        [ $(( flags & 512 )) -ne 0 ] || fail "the tick log's fault_flags $flags lack the velocity saturation bit 0x200"
        [ $(( flags & 1024 )) -ne 0 ] || fail "the tick log's fault_flags $flags lack the implausible velocity bit 0x400"
        stop=$(sed -n 's/^lifecycle: tick \([0-9]*\): STEP -> DAMPING.*/\1/p' "$work/fw.out")
        delay=$(( stop - $(fault_tick 1.5) ))
        [ "$delay" -ge 9 ] && [ "$delay" -le 14 ] || fail "stopped $delay ticks after the fault (expected 11 +- 2)"
        check "the firmware decoded left abduction qd = $qd rad/s (below its 67.5 rad/s limit) flagged saturated and implausible (fault_flags $flags); stopped $delay ticks after the fault" ;;
      imu-nan)
        rejected=$(sed -n 's/^imu_packets: [0-9]* (rejected \([0-9]*\))/\1/p' "$work/fw.out" | tail -n 1)
        [ "${rejected:-0}" -ge 5 ] || fail "IMU packets rejected: ${rejected:-none}"
        check "pat-firmware rejected $rejected IMU packets (NaN gyro x, checksum correct)" ;;
    esac
    ;;
  can-closed)
    # The interface is gone (for SocketCAN: ip link set can0 down gives ENETDOWN; here the peer's socket closes):
    # the firmware's receive fails, it cannot command anything any more and goes OFF with the reason latched.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    start --duration 3 --fault can-closed@1.5
    wait "$sim_pid"
    cat "$work/sim.out"
    grep -q "error: the CAN socket was closed" "$work/sim.out" || fail "pat-sim hil did not close its CAN end"
    # The bus never comes back: the firmware keeps retrying the off sequence (every send fails), stays in
    # DAMPING with the fault latched and says so, until the operator's `off` ends it.
    wait_for_safe_off_retries
    grep -q "^state: DAMPING" <<< "$status" && grep -q "^fault_latched: yes" <<< "$status" &&
      grep -q "^reason: bus error" <<< "$status" || fail "pat-ctl status while retrying: $(echo "$status" | head -n 3)"
    grep -q "^safe_off: retrying (attempts [0-9]*, motors confirmed off 0/6)" <<< "$status" || fail "safe_off line: $status"
    errors=$(echo "$status" | sed -n 's/^transport_errors: \([0-9]*\)/\1/p')
    [ "${errors:-0}" -ge $(( attempts * 12 )) ] || fail "transport_errors $errors for $attempts attempts of 12 frames"
    check "pat-ctl status: DAMPING (bus error, latched), safe_off retrying, $attempts attempts, transport_errors $errors"
    grep -q "lifecycle: .*STEP -> DAMPING (bus error" "$work/fw.out" || fail "no STEP -> DAMPING (bus error)"
    grep -q "lifecycle: .*DAMPING -> OFF" "$work/fw.out" && fail "went OFF with the motors not confirmed off"
    "$ctl" --socket "$work/operator.sock" off > /dev/null 2>&1 || fail "pat-ctl off refused"
    for _ in $(seq 100); do grep -q "DAMPING -> OFF" "$work/fw.out" && break; sleep 0.05; done
    status=$("$ctl" --socket "$work/operator.sock" status 2>&1)
    kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
    grep -q "lifecycle: .*DAMPING -> OFF (operator: off)" "$work/fw.out" || fail "the operator's off did not end it: $(grep lifecycle: "$work/fw.out" | tail -n 1)"
    grep -q "^state: OFF" <<< "$status" && grep -q "^fault_latched: yes" <<< "$status" &&
      grep -q "^safe_off: abandoned (attempts [0-9]*, motors confirmed off 0/6)" <<< "$status" ||
      fail "pat-ctl status after off: $(echo "$status" | grep -E '^(state|fault_latched|safe_off)')"
    check "pat-ctl off: DAMPING -> OFF (operator: off), fault still latched, safe_off abandoned with 0/6 confirmed"
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM"
    check "pat-firmware still answered its operator and exited 0 on SIGTERM"
    ;;
  can-closed-sigterm)
    # SIGTERM while the off sequence is being retried (the interface is gone for good): the firmware ends the
    # retry, says that the motors were not confirmed off, exits 0, and its MCAP log (/lifecycle) shows the retry
    # and its end.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    sed -i -e "s#^path = .*pat-firmware.csv#path = $work/fw.mcap#" "$work/robot.cfg"
    grep -q "^path = $work/fw.mcap" "$work/robot.cfg" || fail "could not set log.path in the robot configuration"
    start --duration 3 --fault can-closed@1.5
    wait "$sim_pid"
    wait_for_safe_off_retries
    kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM"
    line=$(grep -m 1 "lifecycle: .*DAMPING -> OFF (bus error; shutdown before the motors confirmed off (0/6, [0-9]* attempts))" "$work/fw.out") ||
      fail "no DAMPING -> OFF (shutdown before the motors confirmed off): $(grep lifecycle: "$work/fw.out" | tail -n 1)"
    check "SIGTERM after $attempts retried attempts: ${line#*: } and exit 0"
    grep -A 3 "final status:" "$work/fw.out" | grep -q "^state: OFF" ||
      fail "the final status does not say OFF: $(grep -A 3 'final status:' "$work/fw.out")"
    grep -q "^safe_off: abandoned (attempts [0-9]*, motors confirmed off 0/6)" "$work/fw.out" ||
      fail "the final status does not say safe_off abandoned"
    check "the final status after SIGTERM: state OFF, safe_off abandoned, 0/6 motors confirmed off"
    command -v node > /dev/null || fail "node not found: scripts/install-deps.sh installs it"
    runs=$(node "$src/tools/replay/check_mcap.mjs" "$work/fw.mcap" --runs /lifecycle:safe_off --runs /lifecycle:state) ||
      fail "the firmware's MCAP log did not read back: $runs"
    echo "$runs" | grep "^runs"
    grep -Eq '^runs /lifecycle safe_off: "idle" x[0-9]+ -> "retrying" x[0-9]+ -> "abandoned" x[0-9]+$' <<< "$runs" ||
      fail "/lifecycle safe_off is not idle -> retrying -> abandoned"
    grep -Eq '^runs /lifecycle state: .*"STEP" x[0-9]+ -> "DAMPING" x[0-9]+ -> "OFF" x[0-9]+$' <<< "$runs" ||
      fail "/lifecycle state does not end STEP -> DAMPING -> OFF"
    check "the MCAP log's /lifecycle: safe_off idle -> retrying -> abandoned, state STEP -> DAMPING -> OFF"
    ;;
  bus-off-retry)
    # The bus goes off for 0.5 s at 1.5 s of stepping (pat-sim's bus-off-for: one CAN_ERR_BUSOFF error frame,
    # then every frame the firmware sends is lost and no reply comes, as from a controller that stays bus-off and
    # whose kernel restarts it after restart-ms), then works again. The firmware retries the off sequence every
    # can.safe_off_retry_ms (100 ms) and goes OFF only once every motor has answered it.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    start --duration 3 --fault bus-off-for:500@1.5
    wait "$sim_pid"
    cat "$work/sim.out"
    for _ in $(seq 100); do grep -q "DAMPING -> OFF" "$work/fw.out" && break; sleep 0.05; done
    status=$("$ctl" --socket "$work/operator.sock" status 2>&1)
    kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
    check_stop "bus error"
    line=$(grep -m 1 "lifecycle: .*DAMPING -> OFF (bus error; all 6 motors confirmed off after " "$work/fw.out") ||
      fail "no DAMPING -> OFF with the motors confirmed off: $(grep lifecycle: "$work/fw.out" | tail -n 1)"
    attempts=$(echo "$line" | sed -n 's/.*confirmed off after \([0-9]*\) attempts)$/\1/p')
    # Attempts at 0, 100, ..., 500 ms after the fault: five into the dead bus, the sixth (or, at the boundary,
    # the seventh) after it is back.
    [ "${attempts:-0}" -ge 6 ] && [ "${attempts:-0}" -le 7 ] || fail "confirmed after '$attempts' attempts (expected 6 or 7): $line"
    fault=$(sed -n 's/^lifecycle: tick \([0-9]*\): STEP -> DAMPING.*/\1/p' "$work/fw.out")
    off=$(echo "$line" | sed -n 's/^lifecycle: tick \([0-9]*\):.*/\1/p')
    # 0.5 s is 250 ticks; after the bus is back the next attempt comes within one period (50 ticks), answered
    # on the tick after it.
    [ $(( off - fault )) -ge 250 ] && [ $(( off - fault )) -le 302 ] || fail "OFF $(( off - fault )) ticks after the fault (expected 250..302)"
    check "$line: $(( off - fault )) ticks after the fault"
    # The tick log: DAMPING with safe_off retrying from the fault to the confirmation, attempts counting up by one
    # per 50 ticks; the last row confirmed.
    log=$(awk -F, 'NR == 2 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
                   NR > 2 && $(c["safe_off"]) == "retrying" { n++; if ($3 != "DAMPING") bad++; a = $(c["safe_off_attempts"]) }
                   NR > 2 { last = $(c["safe_off"]) " " $(c["safe_off_attempts"]) " " $(c["safe_off_confirmed"]) }
                   END { printf "%d %d %d %s", n, bad, a, last }' "$work/pat-firmware.csv")
    set -- $log
    [ "$1" -ge 250 ] && [ "$2" -eq 0 ] && [ "$4" = confirmed ] && [ "$5" = "$attempts" ] && [ "$6" = 6 ] ||
      fail "tick log: retrying rows $1 (not DAMPING $2), last attempts while retrying $3, last row '$4 $5 $6'"
    check "tick log: $1 DAMPING rows with safe_off retrying (attempts up to $3), then confirmed, $5 attempts, 6/6 motors"
    grep -q "^state: OFF" <<< "$status" && grep -q "^fault_latched: yes" <<< "$status" &&
      grep -q "^safe_off: confirmed (attempts $attempts, motors confirmed off 6/6)" <<< "$status" ||
      fail "pat-ctl status: $(echo "$status" | grep -E '^(state|reason|fault_latched|safe_off)')"
    check "pat-ctl status: OFF, fault latched, $(echo "$status" | grep '^safe_off:')"
    # What the simulator saw: frames lost while the bus was off (at least the five attempts of 12 frames), and,
    # from the moment it was back, zero torque and one exit-motor-mode frame per motor, nothing after; every
    # emulated motor out of motor mode at the end.
    lost=$(sed -n 's/^  bus off: \([0-9]*\) frames from pat-firmware lost.*/\1/p' "$work/sim.out")
    [ "${lost:-0}" -ge 60 ] || fail "frames lost while off: '${lost}' (expected at least 5 x 12)"
    grep -q "bus off: .* motor mode at the end: 0 0 0 0 0 0$" "$work/sim.out" || fail "a motor still in motor mode: $(grep 'bus off:' "$work/sim.out")"
    line=$(grep "on the bus after the run" "$work/sim.out")
    grep -q "damping commands 0, zero-torque 6, other 0; exit motor mode per motor: 1 1 1 1 1 1; commands after exit 0" <<< "$line" ||
      fail "after the bus came back, not zero torque then one exit per motor: $line"
    check "pat-sim: $lost frames lost while off; after the bus was back zero torque and one exit per motor, every motor out of motor mode"
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM"
    ;;
  imu-accel-bias)
    # Estimator divergence from outside: the only estimator input a sensor can push is the IMU's; a bias inside
    # every plausibility limit is absorbed by the leg-kinematics update (as in process): no stop.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    start --duration 3 --fault imu-accel-bias@1.5; finish
    cat "$work/sim.out"
    grep -q "DAMPING" "$work/fw.out" && fail "the firmware stopped: $(grep DAMPING "$work/fw.out" | head -1)"
    grep -q "lifecycle: .*STEP -> STOP (operator: stop)" "$work/fw.out" || fail "no STEP -> STOP by the operator"
    check "kept stepping to the operator's stop, STEP -> STOP -> OFF"
    # Column acc_x of the tick log after the fault: the bias reached the firmware through the IMU packets.
    col=$(awk -F, 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i == "acc_x") print i }' "$work/pat-firmware.csv")
    from=$(fault_tick 1.6)
    biased=$(awk -F, -v c="$col" -v t="$from" 'NR > 2 && $1 >= t && $3 == "STEP" { n++; if ($c > 100) b++ } END { printf "%d/%d", b, n }' "$work/pat-firmware.csv")
    [ "${biased%/*}" -ge 100 ] && [ "${biased%/*}" = "${biased#*/}" ] || fail "biased acc_x in STEP ticks after 1.6 s: $biased"
    est=$(awk -F, 'NR == 2 { for (i = 1; i <= NF; ++i) if ($i == "est_vx") c = i } NR > 2 && $3 == "STEP" { v = $c < 0 ? -$c : $c; if (v > m) m = v } END { print m + 0 }' "$work/pat-firmware.csv")
    awk -v v="$est" 'BEGIN { exit !(v < 3.0) }' || fail "estimated base speed reached $est m/s"
    check "every STEP tick after the fault read acc_x > 100 m/s^2 ($biased); estimated |vx| stayed at most $est m/s (< 3)"
    check_bus_damped  # the operator's stop
    ;;
  overrun)
    # The kernel stops the real-time process (SIGSTOP) for 0.3 s while it holds the robot stiff: the fault the
    # overrun guard exists for. Real-time mode (no lockstep: the firmware runs on its own clock); the limits are
    # relaxed so that this shared machine's ordinary hiccups do not trip it while a 0.3 s stop always does: 50
    # missed deadlines (0.1 s), consecutive overruns unlimited, 50 stale ticks (0.1 s) for the motors.
    make_configs 100 "$src/sim_host/config/pat.cfg"
    sed -i -e "s/^mode = lockstep.*/mode = realtime/" -e "s/^reply_timeout_us = .*/reply_timeout_us = 500/" \
           -e "s/^max_stale_ticks = .*/max_stale_ticks = 50/" -e "s/^max_missed_deadlines = .*/max_missed_deadlines = 50/" \
           -e "s/^max_consecutive_overruns = .*/max_consecutive_overruns = 1000000/" "$work/robot.cfg"
    grep -q "^max_missed_deadlines = 50$" "$work/robot.cfg" && grep -q "^mode = realtime$" "$work/robot.cfg" ||
      fail "could not relax the robot configuration"
    start --mode realtime --no-step --hold-time 1.0 --duration 5
    for _ in $(seq 600); do grep -q "ENABLE -> HOLD" "$work/fw.out" && break; sleep 0.05; done
    grep -q "ENABLE -> HOLD" "$work/fw.out" || fail "never reached HOLD"
    sleep 1.5  # the hold ramp (1 s) is over and the simulator reads the bus back
    grep -q "DAMPING" "$work/fw.out" && fail "stopped before the fault: $(grep DAMPING "$work/fw.out")"
    kill -STOP "$fw_pid"; sleep 0.3; kill -CONT "$fw_pid"
    wait "$sim_pid"
    cat "$work/sim.out"
    status=$("$ctl" --socket "$work/operator.sock" status 2>&1)
    kill -TERM "$fw_pid"; wait "$fw_pid"; fw_rc=$?; fw_pid=""
    line=$(grep -m 1 "lifecycle: .*HOLD -> DAMPING (tick overran its deadline: " "$work/fw.out") ||
      fail "no HOLD -> DAMPING for the overrun: $(grep lifecycle: "$work/fw.out" | tail -n 2)"
    missed=$(echo "$line" | sed -n 's/.*: \([0-9]*\) deadlines (\([0-9]*\) ms) missed, more than 50)$/\1/p')
    ms=$(echo "$line" | sed -n 's/.*: \([0-9]*\) deadlines (\([0-9]*\) ms) missed, more than 50)$/\2/p')
    # 0.3 s are 150 periods; the stop is at least that long, and not much longer on a machine that runs the shell.
    [ "${missed:-0}" -ge 145 ] && [ "${missed:-0}" -le 1000 ] && [ "$ms" -eq $(( missed * 2 )) ] ||
      fail "missed deadlines '$missed' ($ms ms): expected at least 145 for a 0.3 s stop: $line"
    grep -q "lifecycle: .*DAMPING -> OFF (tick overran its deadline: $missed deadlines" "$work/fw.out" ||
      fail "DAMPING did not end in OFF with the reason kept"
    check "SIGSTOP 0.3 s in HOLD: HOLD -> DAMPING (tick overran its deadline: $missed deadlines ($ms ms) missed, more than 50) -> OFF"
    # The tick log: the tick after the gap is in DAMPING, and its time (the deadline it ran for) lies the skipped
    # periods after the previous tick's.
    tick=$(echo "$line" | sed -n 's/^lifecycle: tick \([0-9]*\):.*/\1/p')
    logged=$(awk -F, -v t="$tick" '$1 == t - 1 { before = $2 } $1 == t { printf "%s %.0f", $3, 1000 * ($2 - before) }' "$work/pat-firmware.csv")
    [ "${logged%% *}" = DAMPING ] && [ "${logged#* }" -eq $(( ms + 2 )) ] ||
      fail "the tick log at tick $tick: '$logged' (expected DAMPING, $(( ms + 2 )) ms after the previous tick)"
    check "the tick log at tick $tick: state DAMPING, ${logged#* } ms after the previous tick"
    overruns=$(echo "$status" | sed -n 's/^overruns: \([0-9]*\)/\1/p')
    [ "${overruns:-0}" -ge 1 ] || fail "pat-ctl status shows no overrun: $status"
    check "pat-ctl status: overruns $overruns"
    check_bus_damped 400  # about 1 s x 500 Hz x 6 motors of damping
    [ "$fw_rc" -eq 0 ] || fail "pat-firmware exited $fw_rc after SIGTERM"
    ;;
  walk-commands)
    # pat-ctl walk from the simulator's script at fixed simulated times: applied and clamped, a timed walk expiring,
    # step returning to stepping in place; each reaches the controller on the tick after it was queued.
    make_configs 500 "$src/sim_host/config/pat.cfg"
    cat > "$work/script.txt" <<'SCRIPT'
0.5 ctl walk 0.2 0 0
1.5 ctl walk 0.8 0.1 -0.9
2.5 ctl walk 0 0 0.4 --for 1
4.0 ctl walk 0 -0.1 0.01
5.0 ctl step
5.5 ctl walk 0.1 0 0
6.0 ctl walk 0 0 0
SCRIPT
    walk_run 7
    for line in "walk 0.2 0 0 -> applied vx 0.18 vy 0.00 wz 0.00" \
                "walk 0.8 0.1 -0.9 -> applied vx 0.25 vy 0.08 wz -0.50 (vx clamped from 0.8; wz clamped from -0.9)" \
                "walk 0 0 0.4 --for 1 -> applied vx 0.00 vy 0.00 wz 0.35" \
                "walk 0 -0.1 0.01 -> applied vx 0.00 vy -0.08 wz 0.00 (wz inside the deadband: 0.01)" \
                "step -> accepted" "walk 0 0 0 -> applied vx 0.00 vy 0.00 wz 0.00"; do
      grep -qF "$line" "$work/sim.out" || fail "no script outcome '$line'"
      check "script outcome: $line"
    done
    t=$(teleop_tick "pat-ctl walk 0.2 0 0 until replaced"); near_time "$t" 0.5 1
    [ "$(at cmd_source "$t")" = pat-ctl ] && approx "$(at cmd_vx "$t")" 0.2 &&
      [ "$(at cmd_source $(( t - 1 )))" = none ] || fail "tick log at $t: $(at cmd_source "$t") $(at cmd_vx "$t")"
    check "tick $t: pat-ctl walk 0.2 0 0 reached the controller (tick log: source pat-ctl, cmd_vx 0.2)"
    # The applied command: never faster than 0.5 m/s^2, reaching 0.18 m/s.
    col applied_vx | awk -v t="$t" '$1 >= t - 1 && $1 < t + 600 { if (seen && ($2 - p > 0.001 + 1e-12 || p - $2 > 0.001 + 1e-12)) bad++; p = $2; seen = 1; if ($2 > 0.18 - 1e-12 && $2 < 0.18 + 1e-12) reach = 1 }
                                   END { exit !(bad == 0 && reach) }' || fail "applied vx did not ramp at 0.5 m/s^2 to 0.18"
    check "applied vx ramps at 0.5 m/s^2 (0.001 per tick) to 0.18 m/s"
    e=$(teleop_tick "pat-ctl walk expired"); w=$(teleop_tick "pat-ctl walk 0 0 0.4 for 1 s")
    # now > valid_until: 500 ticks of 2 ms make 1 s; the tick after is the first past it (or, by the last bit of
    # the sum, the 500th itself: whichever, the controller's shaper decides on the same tick).
    [ -n "$e" ] && [ $(( e - w )) -ge 500 ] && [ $(( e - w )) -le 501 ] || fail "the timed walk (tick $w) expired at tick '$e' (expected 500-501 ticks later)"
    [ "$(at cmd_source "$e")" = none ] && [ "$(at cmd_source $(( e - 1 )))" = pat-ctl ] || fail "source at the expiry: $(at cmd_source "$e")"
    check "walk --for 1 from tick $w expired at tick $e ($(( e - w )) ticks later), source none; the controller ramps it down"
    s5=$(teleop_tick "pat-ctl step: walking command dropped"); near_time "$s5" 5.0 1
    [ "$(at cmd_source "$s5")" = none ] && approx "$(at cmd_vy "$s5")" 0 0 || fail "pat-ctl step did not zero the command"
    check "tick $s5: pat-ctl step: back to stepping in place (command zero)"
    ;;
  walk-course)
    # Issue 26's course from pat-ctl walk, every 5 s a new command at the shipped limits (forward, left, backward,
    # right, turning left and right in place, then stepping in place): the firmware's trajectory must be the in-process
    # pat-sim walk --profile run's, bit for bit (walk_run), and every command must reach the controller on its tick.
    make_configs 500 "$src/sim_host/config/pat.cfg"
    cat > "$work/script.txt" <<'SCRIPT'
0.5 ctl walk 0.25 0 0
5.5 ctl walk 0 0.15 0
10.5 ctl walk -0.25 0 0
15.5 ctl walk 0 -0.15 0
20.5 ctl walk 0 0 0.5
25.5 ctl walk 0 0 -0.5
30.5 ctl walk 0 0 0
SCRIPT
    walk_run 32
    n=0
    for spec in "0.5 vx 0.25" "5.5 vy 0.15" "10.5 vx -0.25" "15.5 vy -0.15" "20.5 wz 0.5" "25.5 wz -0.5"; do
      set -- $spec
      t=$(( $(step_tick) + $(awk -v t="$1" 'BEGIN { printf "%d", t / 0.002 + 0.5 }') + 1 ))
      approx "$(at cmd_$2 "$t")" "$3" && [ "$(at cmd_source "$t")" = pat-ctl ] ||
        fail "tick $t ($1 s after STEP): cmd_$2 $(at cmd_$2 "$t"), source $(at cmd_source "$t") (expected $3 from pat-ctl)"
      n=$(( n + 1 ))
    done
    check "each of the $n commands reached the controller on STEP tick + t / 0.002 + 1 (tick log cmd_*)"
    ;;
  gamepad-course)
    # The pad drives: dead-man, sticks forward, sideways, turning, release, pat-ctl taking over, the pad taking the
    # command back from it, a refused pat-ctl walk while the pad commands, and the step button while stepping.
    pad_configs
    cat > "$work/script.txt" <<'SCRIPT'
0.3 pad ABS_Y=-16384
0.6 pad BTN_TL=1
1.6 pad ABS_Y=0 ABS_X=-32768
2.6 pad ABS_X=0 ABS_RX=16384
3.6 pad BTN_TL=0
3.8 ctl walk 0.1 0 0
4.4 pad BTN_TL=1
4.6 ctl walk 0.2 0 0
5.4 pad BTN_SOUTH=1
5.5 pad BTN_SOUTH=0
5.8 pad BTN_TL=0
SCRIPT
    walk_run 7 --gamepad "$work/pad"
    t1=$(teleop_tick "dead-man pressed: the pad commands the velocity"); near_time "$t1" 0.6 1
    [ "$(at cmd_source $(( t1 - 1 )))" = none ] && approx "$(at cmd_vx $(( t1 - 1 )))" 0 0 ||
      fail "the stick moved the robot before the dead-man (tick $(( t1 - 1 )))"
    # The mapping: ABS_Y -16384 of -32768..32767 (flat 128): (16383.5 - 128) / (32767.5 - 128) of (0.25 + 0.02) m/s
    # (pat.cfg: walk.max_vx_forward + walk.deadband_linear).
    want=$(awk 'BEGIN { printf "%.6f", (16383.5 - 128) / (32767.5 - 128) * 0.27 }')
    got=$(at cmd_vx "$t1")
    approx "$got" "$want" 1e-6 || fail "pad vx $got (expected $want)"
    [ "$(at cmd_source "$t1")" = gamepad ] && [ "$(at pad_state "$t1")" = commanding ] || fail "tick $t1: not the pad's"
    check "tick $t1: dead-man pressed with the stick half forward: source gamepad, cmd_vx $got (expected $want); nothing before it"
    t2=$(( $(step_tick) + 1 + 1600 / 2 ))
    approx "$(at cmd_vy "$t2")" 0.17 && approx "$(at cmd_vx "$t2")" 0 0 || fail "left stick full left: vy $(at cmd_vy "$t2")"
    approx "$(at applied_vy $(( t2 + 400 )))" 0.15 1e-12 ||
      fail "applied vy $(at applied_vy $(( t2 + 400 ))) 0.8 s after full left (expected the 0.15 m/s limit)"
    check "tick $t2: full left: cmd_vy 0.17 (limit + deadband), applied vy 0.15 m/s (the limit) 0.8 s later"
    t3=$(( $(step_tick) + 1 + 2600 / 2 ))
    wz=$(at cmd_wz "$t3"); want=$(awk 'BEGIN { printf "%.6f", -(16384.5 - 128) / (32767.5 - 128) * 0.55 }')
    approx "$wz" "$want" 1e-6 || fail "pad wz $wz (expected $want)"
    check "tick $t3: right stick half right: cmd_wz $wz (turning right)"
    check_pad_stop "$(teleop_tick "gamepad: dead-man released: zero velocity")" "dead-man released while turning" wz 0.002
    t4=$(teleop_tick "pad takes the command from pat-ctl walk"); near_time "$t4" 4.4 1
    [ "$(at cmd_source $(( t4 - 1 )))" = pat-ctl ] && [ "$(at cmd_source "$t4")" = gamepad ] || fail "the pad did not take over at $t4"
    check "tick $t4: the pad took the command from pat-ctl walk"
    grep -qF "walk 0.2 0 0 -> refused: the gamepad has the command (its dead-man is held)" "$work/sim.out" ||
      fail "pat-ctl walk was not refused while the pad commanded"
    check "pat-ctl walk while the dead-man is held -> refused: the gamepad has the command"
    [ -n "$(teleop_tick "gamepad step: already stepping")" ] || fail "the step button in STEP did not say so"
    check "the step button while stepping: $(grep -m 1 'gamepad step:' "$work/fw.out")"
    t0=$(teleop_tick "gamepad connected: $work/pad")
    [ -n "$t0" ] && [ "$t0" -lt "$(step_tick)" ] || fail "the pad was not connected before STEP (tick '$t0')"
    check "tick $t0 (before STEP): gamepad connected: $work/pad"
    # The simulator's end closes the pad: the firmware's final status (after SIGTERM) has it removed.
    grep -q "^gamepad: absent (" "$work/fw.out" &&
      grep -q "^gamepad_disconnects: 1 (last: end of file (the writer closed))$" "$work/fw.out" || fail "final status: $(grep '^gamepad' "$work/fw.out")"
    check "final status after the simulator closed the pad: $(grep '^gamepad_disconnects:' "$work/fw.out" | tail -1)"
    ;;
  gamepad-release|gamepad-unplug|gamepad-garbage|gamepad-silent)
    # The pad commanding forward, then the event at 1.4 s: the robot steps in place at once (a zero command), the
    # event in the log at its tick.
    case $scenario in
      gamepad-silent) pad_configs -e "s/^silence_ms = 0 .*/silence_ms = 300/" ;;
      *) pad_configs ;;
    esac
    { pad_preamble
      case $scenario in
        gamepad-release) echo "1.4 pad BTN_TL=0" ;;
        gamepad-unplug) echo "1.4 pad unplug" ;;
        gamepad-garbage) printf '1.4 pad garbage 37\n1.6 pad ABS_Y=-16384\n1.8 pad BTN_TL=0\n2.0 pad BTN_TL=1\n2.5 pad BTN_TL=0\n' ;;
        # A pad that keeps reporting (the stick wobbles) until 1.4 s, then nothing with the dead-man held.
        gamepad-silent) awk 'BEGIN { for (i = 5; i <= 14; ++i) printf "%.1f pad ABS_Y=%d\n", i / 10, -16384 - i % 2 }' ;;
      esac; } > "$work/script.txt"
    walk_run 3 --gamepad "$work/pad"
    t1=$(teleop_tick "dead-man pressed: the pad commands the velocity"); near_time "$t1" 0.4 1
    check "tick $t1: dead-man pressed: the pad commands (cmd_vx $(at cmd_vx "$t1"))"
    case $scenario in
      gamepad-release) t=$(teleop_tick "gamepad: dead-man released: zero velocity, stepping in place"); near_time "$t" 1.4 1
        check_pad_stop "$t" "dead-man released: zero velocity, stepping in place" ;;
      gamepad-unplug) t=$(teleop_tick "gamepad: pad disconnected: zero velocity, stepping in place"); near_time "$t" 1.4 1
        check_pad_stop "$t" "pad disconnected (unplugged): zero velocity, stepping in place"
        [ "$(at pad_state "$t")" = absent ] || fail "pad_state at $t: $(at pad_state "$t")"
        grep -q "^gamepad: absent (" "$work/fw.out" && grep -q "^gamepad_disconnects: 1 (last: end of file (the writer closed))$" "$work/fw.out" ||
          fail "final status: $(grep '^gamepad' "$work/fw.out")"
        check "final status: $(grep '^gamepad:' "$work/fw.out" | tail -1); $(grep '^gamepad_disconnects:' "$work/fw.out" | tail -1)" ;;
      gamepad-garbage) t=$(teleop_tick "gamepad: garbage in the pad's event stream: zero velocity, stepping in place"); near_time "$t" 1.4 1
        check_pad_stop "$t" "garbage in the pad's event stream: zero velocity, stepping in place"
        [ "$(at pad_faults "$t")" = 1 ] && [ "$(at pad_state "$t")" = rearm ] || fail "pad at $t: faults $(at pad_faults "$t"), state $(at pad_state "$t")"
        check "tick $t: pad_faults 1, pad_state rearm (the dead-man is still held: it must be released and pressed again)"
        t2=$(grep "^teleop: tick [0-9]*: gamepad: dead-man pressed: the pad commands" "$work/fw.out" | sed -n '2s/^teleop: tick \([0-9]*\):.*/\1/p')
        near_time "$t2" 2.0 1
        check "tick $t2: released and pressed again after the garbage: the pad commands again"
        grep -q "^gamepad_garbage_records: 1 (bytes [1-9][0-9]*, " "$work/fw.out" || fail "final status: $(grep '^gamepad_garbage' "$work/fw.out")"
        check "final status: $(grep '^gamepad_garbage_records:' "$work/fw.out" | tail -1)" ;;
      gamepad-silent) t=$(teleop_tick "gamepad: pad silent (no event for"); near_time "$t" 1.7 2
        check_pad_stop "$t" "$(grep -m 1 'gamepad: pad silent' "$work/fw.out" | sed 's/^teleop: tick [0-9]*: //')" ;;
    esac
    ;;
  gamepad-loss-damp)
    # gamepad.on_loss = damp: the pad unplugged while it commands damps the robot, with the reason latched.
    pad_configs -e "s/^on_loss = step .*/on_loss = damp/"
    { pad_preamble; echo "1.4 pad unplug"; } > "$work/script.txt"
    start --duration 3 --script "$work/script.txt" --gamepad "$work/pad"; finish
    cat "$work/sim.out"
    grep "^teleop:" "$work/fw.out"
    t=$(teleop_tick "gamepad: pad disconnected: zero velocity, damping"); near_time "$t" 1.4 1
    check "tick $t: $(grep -m 1 'pad disconnected' "$work/fw.out" | sed 's/^teleop: tick [0-9]*: //')"
    check_stop "gamepad lost: damp"
    check_bus_damped
    ;;
  live-view)
    # pat-firmware's live view with Foxglove's client library (tools/replay/check_live.mjs: channels and schemas,
    # subscribe, decoded messages against the MCAP checks' schemas, rates, unsubscribe) and every bad client while
    # the robot steps; the run paced at real time (pat-sim hil --pace 1) for the clients' wall-clock timeouts.
    # The firmware's side: each bad client's reason, the one that never reads disconnected ("not reading"), and
    # the control loop untouched: the true state bit-identical to the in-process run, zero allocations on the
    # control thread, no overrun, no late MPC result, no log record dropped, the RSS bounded.
    make_configs 500 "$src/sim_host/config/pat.cfg"
    sed -i -e "s#^path = .*pat-firmware.csv#path = $work/fw.mcap#" -e "/^\[live\]/,/^\[/ s#^max_clients = .*#max_clients = 3#" \
      "$work/robot.cfg"
    grep -q "^path = $work/fw.mcap" "$work/robot.cfg" && grep -q "^max_clients = 3" "$work/robot.cfg" ||
      fail "could not set log.path and live.max_clients"
    command -v node > /dev/null || fail "node not found: scripts/install-deps.sh installs it"
    "$sim" step --duration 40 --out "$work/inproc" > "$work/inproc.out" 2>&1 || fail "in-process pat-sim step: $(tail -n 3 "$work/inproc.out")"
    # Under a sanitizer (RMPWBC_SANITIZER_BUILD, test/hil/CMakeLists.txt) the firmware is several times slower: at
    # half real time its non-real-time thread keeps up on two cores, so "no log record dropped" is still checked.
    pace=1
    [ -n "${RMPWBC_SANITIZER_BUILD:-}" ] && pace=0.5
    start --duration 40 --pace "$pace"
    for _ in $(seq 200); do grep -q "live view .* on ws://" "$work/fw.out" && break; sleep 0.05; done
    url=$(sed -n 's#^pat-firmware: live view .* on \(ws://[0-9.]*:[0-9]*\),.*#\1#p' "$work/fw.out")
    [ -n "$url" ] || fail "pat-firmware printed no live view address"
    grep -q "^pat-firmware: live view (Foxglove WebSocket, foxglove.websocket.v1) on ws://127.0.0.1:[0-9]*, at most 3 clients$" \
      "$work/fw.out" || fail "the live view is not on loopback with 3 clients: $(grep 'live view' "$work/fw.out")"
    for _ in $(seq 400); do grep -q "HOLD -> STEP" "$work/fw.out" && break; sleep 0.05; done
    grep -q "HOLD -> STEP" "$work/fw.out" || fail "never reached STEP"
    rss() { sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$fw_pid/status" 2>/dev/null; }
    rss_before=$(rss)
    ( while kill -0 "$fw_pid" 2>/dev/null; do rss >> "$work/rss.txt"; sleep 0.2; done ) &
    sampler_pid=$!
    # Under a sanitizer (RMPWBC_SANITIZER_BUILD, test/hil/CMakeLists.txt) the rates, the watcher's gaps and the
    # records not handed over are wall-clock properties of a program running several times slower: not checked.
    # The same holds for the log's ring: beside another test, with the live view's threads and six clients, the
    # ASan log writer can fall more than its 1,024 records behind even at half pace (21 dropped of 21,901 in CI).
    rates=(--rates "/tf=50,/joint_states=50,/sensors=20,/base_state=20,/controller/status=50,/timing=10,/lifecycle=5")
    handed_over=0 ring_dropped=0
    if [ -n "${RMPWBC_SANITIZER_BUILD:-}" ]; then
      rates=(); handed_over='[0-9]*' ring_dropped='[0-9]*'
      echo "sanitizer build: paced at 0.5 of real time; rates, gaps, records not handed over and log records dropped not checked (wall-clock properties; the Release build checks them)"
    fi
    node "$src/tools/replay/check_live.mjs" "$url" --schemas-out "$work/advertised.json" --seconds 3 --min-count 2 \
      --bad all --max-clients 3 --stall-seconds 12 \
      --expect "/tf=foxglove.FrameTransforms,/joint_states=rmpwbc.JointStates,/sensors=rmpwbc.SensorFrame,/base_state=rmpwbc.BaseState,/controller/status=rmpwbc.ControllerStatus,/timing=rmpwbc.Timing,/lifecycle=rmpwbc.Lifecycle" \
      "${rates[@]}" || fail "check_live"
    rss_after=$(rss)
    live=$("$ctl" --socket "$work/operator.sock" status 2>&1) || fail "pat-ctl status: $live"
    grep -q "^live: listening ws://127.0.0.1:[0-9]* (clients 0 of 3; connections [0-9]*, refused 3, disconnected [1-9][0-9]*; published [1-9][0-9]*, dropped [1-9][0-9]*; records not handed over $handed_over)$" <<< "$live" ||
      fail "pat-ctl status: $(echo "$live" | grep '^live')"
    grep -q "^live_closed [0-9]*: 127.0.0.1:[0-9]*: refused: too many clients (3 connected, at most 3)" <<< "$live" ||
      fail "pat-ctl status does not list the refused client: $(echo "$live" | grep '^live')"
    check "pat-ctl status: $(echo "$live" | grep '^live:')"
    finish
    cat "$work/sim.out"
    [ "$fw_rc" -eq 0 ] && [ "$sim_rc" -eq 0 ] || fail "pat-firmware exit $fw_rc, pat-sim hil exit $sim_rc (both 0 expected)"
    check "the robot stepped 40 s to the end, pat-firmware exited 0 after SIGTERM"
    for want in "refused: offered no supported subprotocol" "refused: a plain HTTP request, not a WebSocket upgrade" \
                "disconnected: sent a message of more than 65536 bytes (closed with 1009)" \
                "disconnected: broke the WebSocket protocol: The WebSocket frame was unmasked (closed with 1002)" \
                "disconnected: broke the WebSocket protocol: The WebSocket frame contained an illegal opcode (closed with 1002)" \
                "refused: too many clients (3 connected, at most 3)"; do
      grep -q "^live: client [0-9]* ([0-9.:]*): $want" "$work/fw.out" || fail "no client ended with '$want'"
    done
    check "pat-firmware's reasons: subprotocol, plain HTTP, 1009, 1002 (unmasked, bad opcode), too many clients"
    stalled=$(grep -m 1 "): disconnected: not reading" "$work/fw.out") ||
      fail "the client that never read was not disconnected: $(grep '^live: client' "$work/fw.out" | tail -n 8)"
    check "never-reads: $stalled"
    grep -q "^control_thread_allocations: 0$" "$work/fw.out" || fail "the control thread allocated after start-up"
    grep -q "^overruns: 0$" "$work/fw.out" || fail "overruns: $(grep '^overruns' "$work/fw.out")"
    grep -q "^mpc_requests: [1-9][0-9]* (late 0)$" "$work/fw.out" || fail "MPC results late or no MPC"
    grep -q "log_records: [0-9]* (dropped $ring_dropped)" "$work/fw.out" || fail "log records dropped: $(grep '^log_records' "$work/fw.out")"
    grep -q "^log_file: closed (messages [1-9][0-9]*, chunks [1-9][0-9]*, bytes [1-9][0-9]*, lost 0)$" "$work/fw.out" ||
      fail "the log lost messages: $(grep '^log_file' "$work/fw.out")"
    check "the control thread did not notice: zero allocations, no overrun, no late MPC result, $(grep '^log_records' "$work/fw.out"), the log whole; $(grep '^tick_control_us' "$work/fw.out")"
    same_trajectory "$work/inproc/step.csv" "$work/hil/hil.csv" || fail "the HIL trajectory with the live view differs from the in-process run"
    check "true state bit-identical to the in-process run while the clients came and went"
    rss_max=$(sort -n "$work/rss.txt" | tail -n 1)
    # Bounded: each client at most its queue (1 MiB) and the kernel's send buffer (256 KiB); 3 of them plus slack.
    # Under ASan freed memory waits in its quarantine (and every allocation carries redzones): RSS says nothing there.
    if [ -z "${RMPWBC_SANITIZER_BUILD:-}" ]; then
      [ $(( rss_max - rss_before )) -le 6144 ] || fail "RSS grew from $rss_before KiB to $rss_max KiB with the clients"
      check "RSS of pat-firmware: $rss_before KiB at STEP, at most $rss_max KiB with the clients, $rss_after KiB after them"
    else
      echo "sanitizer build: RSS bound not checked (the sanitizer's allocator keeps freed memory): $rss_before -> $rss_max KiB"
    fi
    node "$src/tools/replay/same_schemas.mjs" "$work/advertised.json" "$work/fw.mcap" || fail "live and logged schemas differ"
    check "the live view advertised the log's channels with the log's schemas"
    ;;
  simulator-killed)
    # pat-sim hil ended (SIGTERM, as when a soak is stopped) while the robot steps in lockstep, three times at
    # different moments: its ends of the CAN socket and of the IMU pseudo-terminal vanish mid-tick. The firmware
    # must notice (a stop with a reason) and still obey SIGTERM: a pseudo-terminal with no writer polls readable
    # for ever, and a sensor wait that was not bounded as a whole spun the control thread at its real-time priority
    # (found by the soak: pat-firmware still running 9 s after SIGTERM; that firmware hung in 2 of 3 such runs).
    make_configs 500 "$src/sim_host/config/pat.cfg"
    for round in 1 2 3; do
      start --duration 60
      for _ in $(seq 400); do grep -q "HOLD -> STEP" "$work/fw.out" && break; sleep 0.05; done
      grep -q "HOLD -> STEP" "$work/fw.out" || fail "round $round: never reached STEP"
      sleep "0.$(( 2 + 2 * round ))"
      kill -TERM "$sim_pid"; wait "$sim_pid" 2>/dev/null
      for _ in $(seq 100); do grep -q "STEP -> DAMPING" "$work/fw.out" && break; sleep 0.05; done
      line=$(grep -m 1 "lifecycle: .*STEP -> DAMPING (" "$work/fw.out") ||
        fail "round $round: no stop within 5 s after the simulator ended: $(grep lifecycle: "$work/fw.out" | tail -n 1)"
      kill -TERM "$fw_pid"
      for _ in $(seq 100); do kill -0 "$fw_pid" 2>/dev/null || break; sleep 0.05; done
      kill -0 "$fw_pid" 2>/dev/null && fail "round $round: pat-firmware still running 5 s after SIGTERM ($(ps -o stat= -p "$fw_pid"))"
      wait "$fw_pid"; fw_rc=$?; fw_pid=""
      [ "$fw_rc" -eq 0 ] || fail "round $round: pat-firmware exited $fw_rc after SIGTERM"
      grep -q "^pat-firmware: signal 15, stopped; final status:" "$work/fw.out" || fail "round $round: no final status after SIGTERM"
      grep -q "^control_thread_allocations: 0$" "$work/fw.out" || fail "round $round: the control thread allocated after start-up"
      check "round $round: the simulator ended in STEP: $line; SIGTERM: exit 0 within 5 s, final state $(sed -n 's/^state: //p' "$work/fw.out" | tail -n 1)"
      rm -f "$work/can0" "$work/imu" "$work/operator.sock"
    done
    ;;
  config-errors)
    base=$src/firmware/app/config/pat-robot-hil.cfg
    try() {  # $1: description, $2: sed expression producing the bad file, $3: text the error must contain
      sed -e "$2" "$base" > "$work/bad.cfg"
      out=$("$fw" --config "$work/bad.cfg" --check 2>&1); rc=$?
      [ $rc -eq 1 ] || fail "$1: exit $rc (expected 1): $out"
      echo "$out" | grep -qF "$3" || fail "$1: message does not name it ('$3'): $out"
      check "$1 -> $out"
    }
    try "missing key" '/^reply_timeout_us/d' "missing key 'can.reply_timeout_us'"
    try "unknown key" 's/^\(baud = .*\)/\1\nbaudrate = 5/' "imu.baudrate"
    try "duplicated key" 's/^\(stale_ms = 10.*\)/\1\nstale_ms = 20/' "'imu.stale_ms' is repeated"
    try "out of range" 's/^control_priority = 80/control_priority = 120/' "realtime.control_priority: 120 is outside the allowed range [1, 99]"
    try "bad transport" 's#^bus = .*#bus = serial:/dev/ttyS0#' "can.bus"
    try "bad motor direction" 's/^left_knee.direction = 1/left_knee.direction = 0/' "motors.left_knee.direction"
    try "duplicate motor id" 's/^right_knee.id = 6/right_knee.id = 5/' "motors."
    try "MPC priority above control" 's/^mpc_priority = 60/mpc_priority = 90/' "realtime.mpc_priority"
    try "bad gamepad device" 's/^device = none .*/device = event3/' "gamepad.device: 'event3' is not none, an absolute path"
    try "unknown gamepad axis" 's/^wz.axis = .*/wz.axis = ABS_JOY/' "gamepad.wz.axis: 'ABS_JOY' is not an absolute axis"
    try "a button with two meanings" 's/^stop = BTN_EAST .*/stop = BTN_TL/' "gamepad.stop: BTN_TL is already gamepad.deadman"
    try "the same axis twice" 's/^vy.axis = .*/vy.axis = ABS_Y/' "gamepad.vy.axis: the same axis as gamepad.vx.axis"
    try "silence too short" 's/^silence_ms = 0 .*/silence_ms = 20/' "gamepad.silence_ms: 20 is below 50 ms"
    out=$("$fw" --config "$work/none.cfg" 2>&1); [ $? -eq 1 ] && grep -q "cannot open" <<< "$out" || fail "missing file: $out"
    check "missing file -> $out"
    out=$("$fw" --config "$work" 2>&1); [ $? -eq 1 ] && grep -q "not a regular file" <<< "$out" || fail "directory: $out"
    check "a directory -> $out"
    out=$("$fw" --bogus 2>&1); [ $? -eq 2 ] || fail "unknown option must exit 2: $out"
    check "unknown option -> exit 2"
    out=$("$ctl" --socket "$work/none.sock" step 2>&1); [ $? -eq 1 ] && grep -q "cannot reach" <<< "$out" || fail "pat-ctl without firmware: $out"
    check "pat-ctl without a firmware -> $out"
    out=$("$ctl" jump 2>&1); [ $? -eq 2 ] || fail "pat-ctl unknown command must exit 2: $out"
    check "pat-ctl unknown command -> exit 2"
    for bad in "walk" "walk 0.1 0" "walk nan 0 0" "walk 0x1 0 0" "walk 0.1 0 inf" "walk 11 0 0" "walk 0.1 0 0 --for 0"                "walk 0.1 0 0 --for" "walk 0.1 0 0 --four 2" "walk 0.1 0 0 --for 2 extra"; do
      out=$("$ctl" --socket "$work/none.sock" $bad 2>&1); rc=$?
      [ $rc -eq 2 ] && grep -q "^pat-ctl: .*walk" <<< "$out" || fail "pat-ctl $bad: exit $rc (expected 2): $out"
      check "pat-ctl $bad -> exit 2: $(echo "$out" | head -1)"
    done
    ;;
  *) echo "unknown scenario $scenario"; exit 2 ;;
esac
echo "PASS: $scenario"
