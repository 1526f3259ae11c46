# The robot firmware on the PREEMPT_RT kernel's CAN stack, against pat-motor-emulator on vcan0:
#   1. pat-ctl hold: OFF -> CONNECT -> ENABLE -> HOLD (no fault), HOLD for 5 s, pat-ctl stop: STOP/OFF;
#      the frames candump saw from a second socket equal the firmware's frames_sent (ids 1..6) and
#      frames_received (id 0) from pat-ctl status, and their sum the frames vcan0 counted as transmitted;
#   2. pat-ctl hold again, then `ip link set vcan0 down` during HOLD: DAMPING with reason "bus error", retrying the
#      motors' safe off while the interface is down; when it is up again, OFF with every motor confirmed off;
#      `ip link set vcan0 up`: the fault stays latched and no motion command (kp or kd > 0) reaches the bus.
# It expects `pat-ctl status` to print `key: value` lines, among them `state: <OFF|CONNECT|ENABLE|HOLD|STEP|
# STOP|DAMPING>`, `reason: <text>` (latched fault reason, `none` without one), `frames_sent: N` and
# `frames_received: N`.
firmware=/opt/rmpwbc/bin/pat-firmware
ctl=/opt/rmpwbc/bin/pat-ctl
emulator=/opt/rmpwbc/bin/pat-motor-emulator
config=/bench/data/pat-robot.cfg
for program in "$firmware" "$ctl" "$emulator"; do
  [ -x "$program" ] || { echo "firmware scenario: $(basename "$program") is not built in this tree: skipped"; exit 77; }
done
[ -r "$config" ] || { echo "firmware scenario: no robot configuration (firmware/app/config/pat-robot.cfg): skipped"; exit 77; }
# The operator socket: [operator] socket = ... (or a flat operator.socket = ...).
socket=$(sed -n -e '/^\[operator\]/,/^\[/s/^[[:space:]]*socket[[:space:]]*=[[:space:]]*\([^ #]*\).*/\1/p' \
                -e 's/^[[:space:]]*operator\.socket[[:space:]]*=[[:space:]]*\([^ #]*\).*/\1/p' "$config" | head -1)
socket=${socket:-/run/pat/operator.sock}
mkdir -p "$(dirname "$socket")"

fail() {
  echo "firmware scenario: FAIL: $*"
  echo "--- pat-ctl status"; "$ctl" --socket "$socket" status
  echo "--- firmware output (last 30 lines)"; tail -30 /tmp/firmware.out
  echo "--- emulator output"; kill -TERM "$emulator_pid" 2>/dev/null; sleep 0.3; cat /tmp/emulator.out
  exit 1
}
# A wrong count is recorded and the scenario goes on, so one run shows every disagreement.
problems=""
problem() { echo "firmware scenario: PROBLEM: $*"; problems="$problems; $*"; }
status() { "$ctl" --socket "$socket" status 2>/dev/null; }
field() { status | sed -n "s/^$1: *//p" | head -1; }
# wait_state <seconds> <state...>: polls every 0.1 s, remembers every state seen in $seen.
wait_state() {
  local limit=$(( $1 * 10 )) n=0 state
  shift
  while [ $n -lt $limit ]; do
    state=$(field state)
    case " $seen " in *" $state "*) ;; *) [ -n "$state" ] && seen="$seen $state" ;; esac
    for wanted in "$@"; do [ "$state" = "$wanted" ] && return 0; done
    sleep 0.1
    n=$((n + 1))
  done
  return 1
}

# candump is the independent observer. Under normal scheduling it starved behind the SCHED_FIFO firmware and
# emulator on a loaded CI host (TCG) and came up 7,260 command frames short (stop 22), so it runs at SCHED_FIFO 85:
# above the firmware's control thread (80), below the emulated motors (90). -d makes it report the frames its
# socket dropped (SO_RXQ_OVFL, "DROPCOUNT" lines in its output), -r a 16 MiB receive buffer (SO_RCVBUFFORCE).
chrt -f 85 candump -d -D -r 16777216 -L vcan0 > /tmp/firmware-bus.log 2>/dev/null &
dump=$!
# The kernel's own count of the frames on vcan0 (vcan counts every frame it transmits): a second observer that
# cannot fall behind.
tx_packets() { cat /sys/class/net/vcan0/statistics/tx_packets; }
tx_before=$(tx_packets)
# The emulator is also the bench's IMU (a pty carrying MIP packets of a robot standing still): imu.device in the
# bench's configuration points at the link (bench-robot-config.awk).
imu=$(sed -n '/^\[imu\]/,/^\[/s/^[[:space:]]*device[[:space:]]*=[[:space:]]*\([^ #]*\).*/\1/p' "$config")
imu=${imu:-/run/pat-bench/imu}
mkdir -p "$(dirname "$imu")"
# SCHED_FIFO 90, above the firmware's control thread (80): the motors are separate hardware on the robot, and
# under software emulation a starved emulator would look like motors that stopped answering.
"$emulator" --interface vcan0 --physics-rate 2000 --priority 90 --imu-pty "$imu" > /tmp/emulator.out 2>&1 &
emulator_pid=$!
sleep 0.3
"$firmware" --config "$config" > /tmp/firmware.out 2>&1 &
firmware_pid=$!
n=0
until status >/dev/null; do
  n=$((n + 1))
  [ $n -lt 100 ] || fail "pat-ctl status got no answer on $socket within 10 s"
  kill -0 $firmware_pid 2>/dev/null || fail "pat-firmware exited at start-up"
  sleep 0.1
done
echo "firmware scenario: started, state $(field state)"

# 1. Hold for 5 s, stop; the counts agree with candump's.
seen=""
"$ctl" --socket "$socket" hold || fail "pat-ctl hold refused"
wait_state 20 HOLD DAMPING || fail "no HOLD within 20 s (states seen:$seen)"
[ "$(field state)" = HOLD ] || fail "went to $(field state) instead of HOLD, reason '$(field reason)'"
echo "firmware scenario: states seen up to HOLD:$seen"
case "$seen" in *DAMPING*|*STEP*|*STOP*) fail "unexpected state on the way to HOLD:$seen" ;; esac
for i in 1 2 3 4 5 6 7 8 9 10; do
  sleep 0.5
  [ "$(field state)" = HOLD ] || fail "left HOLD after $i half-seconds: $(field state), reason '$(field reason)'"
done
echo "firmware scenario: held 5 s"
"$ctl" --socket "$socket" stop || fail "pat-ctl stop refused"
wait_state 20 OFF || fail "not OFF within 20 s after stop (states seen:$seen)"
case "$seen" in *DAMPING*) fail "went through DAMPING on a normal stop:$seen" ;; esac
sleep 0.5  # the last frames and their replies are through
# The lifecycle as the firmware printed it (every transition, `lifecycle: tick N: A -> B (reason)`): polling pat-ctl
# under software emulation is too slow to see the short CONNECT and ENABLE phases.
lifecycle=$(sed -n 's/^lifecycle: tick [0-9]*: \(.*\) (.*/\1/p' /tmp/firmware.out | tr '\n' ',')
echo "firmware scenario: lifecycle the firmware printed: $lifecycle"
case "$lifecycle" in
  "OFF -> CONNECT,CONNECT -> ENABLE,ENABLE -> HOLD,HOLD -> STOP,STOP -> OFF,") ;;
  *) problem "the lifecycle '$lifecycle' is not OFF -> CONNECT -> ENABLE -> HOLD -> STOP -> OFF" ;;
esac
sent=$(field frames_sent)
received=$(field frames_received)
tx_frames=$(( $(tx_packets) - tx_before ))
# A marker frame (id 7FF, which neither the firmware nor the emulator accepts: both filter in the kernel): once
# candump has logged it, it has logged or counted as dropped every frame before it (candump reports drops when the
# next frame arrives).
cansend vcan0 7FF#
n=0
until grep -q ' 7FF#' /tmp/firmware-bus.log; do
  n=$((n + 1))
  [ $n -lt 50 ] || { problem "candump did not log the marker frame within 5 s"; break; }
  sleep 0.1
done
commands=$(grep -c ' 00[1-6]#' /tmp/firmware-bus.log)
replies=$(grep -c ' 000#' /tmp/firmware-bus.log)
# candump prints "DROPCOUNT: dropped N CAN frame(s) on 'vcan0' socket (total drops T)"; the last T is the total.
dropped() { sed -n 's/.*(total drops \([0-9]*\)).*/\1/p' /tmp/firmware-bus.log | tail -1; }
drops=$(dropped)
drops=${drops:-0}
echo "firmware scenario: firmware frames_sent $sent frames_received $received; candump commands $commands replies $replies (dropped by its socket: $drops); vcan0 transmitted $tx_frames"
echo "firmware scenario: control_thread_allocations $(field control_thread_allocations), transport_errors $(field transport_errors)"
[ -n "$sent" ] && [ "$sent" -gt 0 ] || fail "frames_sent missing or zero"
# Every frame vcan0 transmitted in this phase is a command from the firmware or a reply from the emulator.
[ $((commands + replies + drops)) = "$tx_frames" ] ||
  problem "candump saw $commands + $replies frames and dropped $drops, vcan0 transmitted $tx_frames"
[ "$drops" = 0 ] || echo "firmware scenario: candump's socket dropped $drops frames (observer overloaded)"
if [ "$drops" = 0 ]; then
  [ "$sent" = "$commands" ] || problem "frames_sent $sent != $commands command frames on the bus"
  [ "$replies" = "$commands" ] || problem "the emulator answered $replies of $commands commands"
fi
# The firmware reads the replies to its last tick and to the off sequence (zero torque, exit motor mode: 18 frames
# in all) for reply_timeout_us each before it closes the bus; later ones are on the bus but never read. Under
# software emulation they can be late (12 of them in a run on a loaded host).
unread=$((tx_frames - sent - received))
echo "firmware scenario: replies on the bus the firmware did not read (they came after it closed the bus): $unread"
[ "$unread" -ge 0 ] && [ "$unread" -le 18 ] ||
  problem "$unread replies on the bus were not read (frames_sent $sent, frames_received $received, vcan0 $tx_frames)"
if [ -n "$problems" ]; then  # where the frames candump missed were: per motor, and the longest silence in its log
  for id in 1 2 3 4 5 6; do printf 'firmware scenario: candump commands to motor %s: %s\n' $id "$(grep -c " 00$id#" /tmp/firmware-bus.log)"; done
  awk -F'[()]' '/ 00[1-6]#/ { if (last != "" && $2 - last > gap) { gap = $2 - last; at = $2 } last = $2 }
                END { printf "firmware scenario: longest gap between command frames in candump log: %.3f s, ending at %s\n", gap, at }' /tmp/firmware-bus.log
fi

# 2. The interface goes down during HOLD.
seen=""
"$ctl" --socket "$socket" hold || fail "second pat-ctl hold refused"
wait_state 20 HOLD || fail "no HOLD the second time (states seen:$seen)"
sleep 1
ip link set vcan0 down
wait_state 5 DAMPING OFF || fail "still $(field state) 5 s after vcan0 went down"
reason=$(field reason)
echo "firmware scenario: vcan0 down -> $(field state), reason '$reason'"
case "$reason" in *"bus error"*) ;; *) fail "reason '$reason' does not say bus error" ;; esac
# While the interface is down the firmware keeps retrying the motors' safe off (zero torque, exit motor mode) in
# DAMPING, since MIT motors keep their last command (hal/motor/safe_off_recovery.hpp); it must not call them off.
sleep 2
state=$(field state)
safe_off=$(field safe_off)
echo "firmware scenario: 2 s with vcan0 down -> $state, safe_off '$safe_off'"
[ "$state" = DAMPING ] || fail "state $state while the bus is down (expected DAMPING, retrying the safe off)"
case "$safe_off" in retrying*) ;; *) fail "safe_off '$safe_off' while the bus is down (expected retrying)" ;; esac
up_line=$(wc -l < /tmp/firmware-bus.log)
ip link set vcan0 up
wait_state 10 OFF || fail "not OFF within 10 s after the interface came back (states seen:$seen)"
state=$(field state)
reason=$(field reason)
safe_off=$(field safe_off)
echo "firmware scenario: vcan0 up again -> $state, reason '$reason', safe_off '$safe_off'"
case "$reason" in *"bus error"*"confirmed off"*) ;; *) fail "the reason '$reason' does not say bus error, confirmed off" ;; esac
case "$safe_off" in confirmed*) ;; *) fail "safe_off '$safe_off' after the interface came back (expected confirmed)" ;; esac
# Command frames after the interface came back: none may carry gains (a zero-torque or exit frame is fine).
motion=$(tail -n +$((up_line + 1)) /tmp/firmware-bus.log | sed -n 's/.* 00[1-6]#\(.*\)/\1/p' |
         awk '$0 !~ /^FFFFFFFFFFFFFF/ && (substr($0, 8, 3) != "000" || substr($0, 11, 3) != "000")' | wc -l)
echo "firmware scenario: motion commands after the interface came back: $motion"
[ "$motion" = 0 ] || fail "motion restarted by itself ($motion commands with gains)"

kill -TERM $firmware_pid
wait $firmware_pid
echo "firmware scenario: pat-firmware exited with $? after SIGTERM"
kill -TERM $emulator_pid
wait $emulator_pid
kill $dump
grep -E '^(frames_received|replies_sent|link_down_events|imu_packets):' /tmp/emulator.out | sed 's/^/emulator /'
[ -z "$problems" ] || { echo "firmware scenario: FAIL:${problems#;}"; exit 1; }
echo "firmware scenario: PASS"
