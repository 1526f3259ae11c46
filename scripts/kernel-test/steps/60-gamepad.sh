# The operator's gamepad through the kernel's real evdev path, with no hardware: uinput_gamepad (test/hal) makes a
# virtual Xbox-style pad through /dev/uinput (the uinput module), and the unmodified pat-firmware, configured with
# gamepad.device = name:rmpwbc virtual pad (bench-robot-config.awk), must
#   1. find it by name among /dev/input/event* (EVIOCGNAME) and grab it (EVIOCGRAB: a second reader gets EBUSY);
#   2. receive its stick values, normalised with the range the device reports (EVIOCGABS: 11-bit sticks, not the
#      16 bits the firmware assumes without it), and the dead-man: pat-ctl status shows the pad's request;
#   3. detect its removal (read -> ENODEV), zero velocity, and find it again when it comes back.
# In OFF: the control thread takes the pad's snapshots every tick in any state (no motors needed beyond the IMU
# the emulator provides for start-up).
firmware=/opt/rmpwbc/bin/pat-firmware
ctl=/opt/rmpwbc/bin/pat-ctl
emulator=/opt/rmpwbc/bin/pat-motor-emulator
pad=/opt/rmpwbc/bin/uinput_gamepad
config=/bench/data/pat-robot.cfg
for program in "$firmware" "$ctl" "$emulator" "$pad"; do
  [ -x "$program" ] || { echo "gamepad scenario: $(basename "$program") is not built in this tree: skipped"; exit 77; }
done
[ -r "$config" ] || { echo "gamepad scenario: no robot configuration: skipped"; exit 77; }
grep -q "^device = name:rmpwbc virtual pad" "$config" || { echo "gamepad scenario: the bench configuration has no gamepad.device"; exit 1; }
[ -c /dev/uinput ] || { echo "gamepad scenario: FAIL: no /dev/uinput (the uinput module is not loaded)"; exit 1; }
socket=$(sed -n -e '/^\[operator\]/,/^\[/s/^[[:space:]]*socket[[:space:]]*=[[:space:]]*\([^ #]*\).*/\1/p' "$config" | head -1)
socket=${socket:-/run/pat/operator.sock}
mkdir -p "$(dirname "$socket")"

cleanup() {
  exec 3>&-
  [ -n "${pad_pid:-}" ] && kill "$pad_pid" 2>/dev/null
  [ -n "${firmware_pid:-}" ] && kill -TERM "$firmware_pid" 2>/dev/null
  [ -n "${emulator_pid:-}" ] && kill -TERM "$emulator_pid" 2>/dev/null
  sleep 0.3
}
fail() {
  echo "gamepad scenario: FAIL: $*"
  echo "--- pat-ctl status (gamepad)"; "$ctl" --socket "$socket" status 2>&1 | grep -E '^(state|gamepad|command)'
  echo "--- uinput_gamepad"; cat /tmp/pad.out 2>/dev/null
  echo "--- firmware output (last 20 lines)"; tail -20 /tmp/gamepad-firmware.out
  cleanup
  exit 1
}
status() { "$ctl" --socket "$socket" status 2>/dev/null; }
field() { status | sed -n "s/^$1: *//p" | head -1; }
# wait_field <seconds> <field> <pattern>: polls every 0.1 s until the field matches the (grep -E) pattern.
wait_field() {
  local limit=$(( $1 * 10 )) n=0
  while [ $n -lt $limit ]; do
    field "$2" | grep -Eq "$3" && return 0
    sleep 0.1
    n=$((n + 1))
  done
  return 1
}
# The pad's commands through a FIFO held open on descriptor 3, so it lives until told to quit.
start_pad() {
  rm -f /tmp/pad.in; mkfifo /tmp/pad.in
  "$pad" --name "rmpwbc virtual pad" < /tmp/pad.in > /tmp/pad.out 2>&1 &
  pad_pid=$!
  exec 3> /tmp/pad.in
}
say() { echo "$1" >&3; }

imu=$(sed -n '/^\[imu\]/,/^\[/s/^[[:space:]]*device[[:space:]]*=[[:space:]]*\([^ #]*\).*/\1/p' "$config")
imu=${imu:-/run/pat-bench/imu}
mkdir -p "$(dirname "$imu")"
"$emulator" --interface vcan0 --imu-pty "$imu" > /tmp/gamepad-emulator.out 2>&1 &
emulator_pid=$!
sleep 0.3
"$firmware" --config "$config" > /tmp/gamepad-firmware.out 2>&1 &
firmware_pid=$!
n=0
until status >/dev/null; do
  n=$((n + 1))
  [ $n -lt 100 ] || fail "pat-ctl status got no answer on $socket within 10 s"
  kill -0 $firmware_pid 2>/dev/null || fail "pat-firmware exited at start-up"
  sleep 0.1
done
echo "gamepad scenario: pat-firmware started; before the pad: gamepad: $(field gamepad)"
field gamepad | grep -q "^absent (no input device named 'rmpwbc virtual pad'" || fail "the pad was reported before it existed"

# 1. Found by name, grabbed.
start_pad
wait_field 10 gamepad "^connected 'rmpwbc virtual pad' \(/dev/input/event[0-9]+\), grabbed$" || fail "the firmware did not find and grab the pad"
echo "gamepad scenario: $(grep created /tmp/pad.out)"
echo "gamepad scenario: gamepad: $(field gamepad)"
say check-grab
n=0; until grep -q "check-grab:" /tmp/pad.out; do n=$((n + 1)); [ $n -lt 50 ] || fail "no check-grab answer"; sleep 0.1; done
grep -q "check-grab: EBUSY (grabbed by another process)" /tmp/pad.out || fail "a second reader could grab the pad: $(grep check-grab /tmp/pad.out)"
echo "gamepad scenario: a second reader's EVIOCGRAB: EBUSY (the firmware holds the grab)"

# 2. The dead-man and the sticks. -512 of the device's -1024..1023 (flat 32): (511.5 - 32) / (1023.5 - 32) of
# (0.25 + 0.02) m/s (pat.cfg: walk.max_vx_forward + walk.deadband_linear) = 0.131 forward; with xpad's 16-bit range
# it would be 0.000.
say "report BTN_TL=1 ABS_Y=-512"
wait_field 10 gamepad_teleop "^dead-man held \(commanding\); request vx 0.131 vy 0.000 wz 0.000" ||
  fail "the stick forward with the dead-man held did not reach the firmware: $(field gamepad_teleop)"
echo "gamepad scenario: dead-man and half forward: gamepad_teleop: $(field gamepad_teleop | cut -d';' -f1-2)"
say "report ABS_Y=0 ABS_X=1023 ABS_RX=-1024"
wait_field 10 gamepad_teleop "request vx 0.000 vy -0.170 wz 0.550" ||
  fail "full right and a full left turn did not reach the firmware: $(field gamepad_teleop)"
echo "gamepad scenario: full right, full left turn: gamepad_teleop: $(field gamepad_teleop | cut -d';' -f1-2)"
say "report BTN_TL=0"
wait_field 10 gamepad_teleop "^dead-man released; request vx 0.000 vy 0.000 wz 0.000" ||
  fail "the released dead-man did not zero the request: $(field gamepad_teleop)"
echo "gamepad scenario: dead-man released: gamepad_teleop: $(field gamepad_teleop | cut -d';' -f1-2)"

# 3. Unplugged: the device is destroyed; the firmware reads ENODEV.
say "report BTN_TL=1"
wait_field 10 gamepad_teleop "^dead-man held \(commanding\)" || fail "the dead-man pressed again was not seen"
say quit
exec 3>&-
wait "$pad_pid"; pad_pid=""
# (After the removal the firmware looks for the pad again every 0.5 s: the state then says it is not there, the
# disconnect line keeps why the last one went.)
wait_field 10 gamepad_disconnects "^1 \(last: device removed \(ENODEV\)\)$" || fail "the removal was not detected: $(field gamepad_disconnects)"
field gamepad | grep -q "^absent (" || fail "the pad is not absent after its removal: $(field gamepad)"
wait_field 5 gamepad_teleop "^absent; request vx 0.000 vy 0.000 wz 0.000" || fail "after the removal: $(field gamepad_teleop)"
echo "gamepad scenario: removed while commanding: gamepad_disconnects: $(field gamepad_disconnects); gamepad_teleop: $(field gamepad_teleop | cut -d';' -f1-2)"
grep -q "^teleop: tick [0-9]*: gamepad disconnected (1 so far)" /tmp/gamepad-firmware.out || fail "no disconnect in the firmware's log"

# 4. Plugged in again: found again (discovery every 0.5 s), the dead-man held through it does not count.
start_pad
wait_field 10 gamepad "^connected 'rmpwbc virtual pad' \(/dev/input/event[0-9]+\), grabbed$" || fail "the pad was not found again"
connections=$(field gamepad_reader | sed -n 's/.*connections \([0-9]*\),.*/\1/p')
[ "$connections" = 2 ] || fail "gamepad_reader connections '$connections' (expected 2)"
echo "gamepad scenario: plugged in again: gamepad: $(field gamepad) (connections 2)"
say quit
exec 3>&-
wait "$pad_pid"; pad_pid=""

allocations=$(field control_thread_allocations)
kill -TERM "$firmware_pid"; wait "$firmware_pid"; code=$?; firmware_pid=""
kill -TERM "$emulator_pid" 2>/dev/null; wait "$emulator_pid" 2>/dev/null; emulator_pid=""
echo "gamepad scenario: the firmware's log: $(grep -c '^teleop:' /tmp/gamepad-firmware.out) teleop events:"
grep '^teleop:' /tmp/gamepad-firmware.out | sed 's/^/gamepad scenario:   /'
[ "$allocations" = 0 ] || fail "control_thread_allocations $allocations"
[ "$code" = 0 ] || fail "pat-firmware exited $code after SIGTERM"
echo "gamepad scenario: control_thread_allocations 0; pat-firmware exited 0 after SIGTERM"
exit 0
