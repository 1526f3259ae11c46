#!/usr/bin/env bash
# Every MCAP file the suite writes, read back by the independent reader @mcap/core (tools/replay/check_mcap.mjs):
# the writer's own test file, pat-sim step and push logs (proposed, no-avoidance); each with its expected channels, schemas and counts.
# Usage: mcap_read_back.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/rmpwbc-mcap.XXXXXX); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || fail "node not found: scripts/install-deps.sh installs it (make test does)"
[ -f "$src/tools/replay/node_modules/@mcap/core/package.json" ] || fail "tools/replay/node_modules missing: build the target replay_page (npm ci)"
check() { node "$src/tools/replay/check_mcap.mjs" "$@" || fail "check_mcap $1"; }

# 1. The writer's byte-layout test keeps its file here.
RMPWBC_MCAP_KEEP="$work" "$build/test/log/test_mcap_writer" --gtest_filter='McapWriter.RecordsFollow*' >/dev/null ||
  fail "test_mcap_writer"
check "$work/writer_layout.mcap" --expect "/a=s:2"

# 2. pat-sim step and push: per-tick channels one message per control tick (500 Hz), /scene every 5th tick.
per_tick() {  # ticks -> the --expect list
  local n=$1 s=$(( $1 / 5 ))
  echo "/robot_description=rmpwbc.RobotDescription:1,/tf=foxglove.FrameTransforms:$n,/joint_states=rmpwbc.JointStates:$n,/sensors=rmpwbc.SensorFrame:$n,/base_state=rmpwbc.BaseState:$n,/controller/status=rmpwbc.ControllerStatus:$n,/feet=rmpwbc.Feet:$n,/timing=rmpwbc.Timing:$n,/scene=foxglove.SceneUpdate:$s"
}
"$build/sim_host/pat-sim" step --duration 0.4 --log "$work/step.mcap" > "$work/step.out" || { cat "$work/step.out"; fail "pat-sim step"; }
grep -q "wrote $work/step.mcap" "$work/step.out" || fail "pat-sim step did not report the log"
check "$work/step.mcap" --expect "$(per_tick 200)"
"$build/sim_host/pat-sim" push --duration 2.3 --push-force 60 --push-start 2.14 --log "$work/push.mcap" > "$work/push.out"
rc=$?; [ $rc -le 1 ] || { cat "$work/push.out"; fail "pat-sim push exit $rc"; }
check "$work/push.mcap" --expect "$(per_tick 1150)"
# Without the collision RMPs no capsule pair is evaluated: the distance is null, not a number.
"$build/sim_host/pat-sim" push --strategy no-avoidance --duration 2.3 --push-force 60 --push-start 2.14 \
  --log "$work/push_no_avoidance.mcap" > "$work/push_na.out"
rc=$?; [ $rc -le 1 ] || { cat "$work/push_na.out"; fail "pat-sim push --strategy no-avoidance exit $rc"; }
check "$work/push_no_avoidance.mcap" --expect "$(per_tick 1150)"

# 3. A bad --log is a usage error before the run.
"$build/sim_host/pat-sim" step --duration 0.1 --log /nonexistent-folder/x.mcap > "$work/bad.out" 2>&1
[ $? -eq 2 ] && grep -q "nonexistent-folder" "$work/bad.out" || { cat "$work/bad.out"; fail "bad --log not refused"; }

# 4. The checker itself fails on a damaged file or a wrong expectation (so that the checks above can fail).
mkdir -p "$work/damaged"
size=$(stat -c %s "$work/step.mcap")
head -c $(( size - 100 )) "$work/step.mcap" > "$work/damaged/truncated"
cp "$work/step.mcap" "$work/damaged/flipped"
printf '\x00' | dd of="$work/damaged/flipped" bs=1 seek=$(( size / 2 )) conv=notrunc status=none
for f in truncated flipped; do
  node "$src/tools/replay/check_mcap.mjs" "$work/damaged/$f" > "$work/damaged/$f.out" 2>&1 &&
    fail "check_mcap accepted a $f file"
  echo "a $f file is refused: $(tail -n 1 "$work/damaged/$f.out")"
done
node "$src/tools/replay/check_mcap.mjs" "$work/step.mcap" --expect "$(per_tick 199)" > /dev/null 2>&1 &&
  fail "check_mcap accepted a wrong message count"
echo "a wrong expected count is refused"

# Every .mcap written here was checked.
n=$(ls "$work"/*.mcap | wc -l); [ "$n" -eq 4 ] || fail "expected 4 MCAP files, found $n"
echo "OK: $n MCAP files read back by @mcap/core"
