#!/usr/bin/env bash
# pat-sim's live view (pat-sim step --live) with Foxglove's own client library (@foxglove/ws-protocol, pinned in
# tools/replay): tools/replay/check_live.mjs checks the handshake, the advertised channels and their schemas (those of
# the MCAP log: same names, same JSON Schemas, the same checks as check_mcap.mjs), subscribe, every message decoded
# and valid, the configured rates, unsubscribe; then the bad clients (no subprotocol, plain HTTP, garbage JSON,
# unknown channels, an oversized message, bad frames, one that never reads, one too many) while a watcher stays
# subscribed without a gap. Here, the server's side: each bad client ended with its reason on pat-sim's output,
# the one that never read disconnected by the server ("not reading") with its messages dropped and counted, the
# run itself complete (exit 0, every frame handed over).
# Usage: live_view.sh PAT_SIM SOURCE_DIR
set -uo pipefail
sim=$1 src=$2
work=$(mktemp -d /tmp/rmpwbc-live.XXXXXX)
sim_pid=""
cleanup() { [ -n "$sim_pid" ] && kill -KILL "$sim_pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- pat-sim output:"; cat "$work/sim.out" 2>/dev/null; exit 1; }
check() { echo "ok: $*"; }
command -v node >/dev/null || fail "node not found: scripts/install-deps.sh installs it (make test does)"
[ -f "$src/tools/replay/node_modules/@foxglove/ws-protocol/package.json" ] ||
  fail "tools/replay/node_modules missing: build the target replay_page (npm ci)"

# The run is paced at real time; 35 s of it cover the checks (about 25 s with a 12 s stall).
"$sim" step --duration 35 --live 0 --live-max-clients 3 --log "$work/step.mcap" > "$work/sim.out" 2>&1 &
sim_pid=$!
for _ in $(seq 200); do grep -q "^live: Foxglove WebSocket" "$work/sim.out" && break; sleep 0.05; done
url=$(sed -n 's#^live: Foxglove WebSocket .* on \(ws://[0-9.]*:[0-9]*\),.*#\1#p' "$work/sim.out")
[ -n "$url" ] || fail "pat-sim printed no live address"
node "$src/tools/replay/check_live.mjs" "$url" --schemas-out "$work/advertised.json" --seconds 3 --min-count 1 --bad all --max-clients 3 --stall-seconds 12 \
  --expect "/robot_description=rmpwbc.RobotDescription,/tf=foxglove.FrameTransforms,/joint_states=rmpwbc.JointStates,/sensors=rmpwbc.SensorFrame,/base_state=rmpwbc.BaseState,/controller/status=rmpwbc.ControllerStatus,/feet=rmpwbc.Feet,/timing=rmpwbc.Timing,/scene=foxglove.SceneUpdate" \
  --rates "/tf=50,/joint_states=50,/controller/status=50,/feet=50,/sensors=20,/base_state=20,/scene=20,/timing=10" ||
  fail "check_live"
wait "$sim_pid"; rc=$?; sim_pid=""
[ "$rc" -eq 0 ] || fail "pat-sim step --live exited $rc"
check "pat-sim step --live ran to the end (exit 0)"

# The server's side of each bad client.
for want in "refused: offered no supported subprotocol" "refused: a plain HTTP request, not a WebSocket upgrade" \
            "disconnected: sent a message of more than 65536 bytes (closed with 1009)" \
            "disconnected: broke the WebSocket protocol: The WebSocket frame was unmasked (closed with 1002)" \
            "disconnected: broke the WebSocket protocol: The WebSocket frame contained an illegal opcode (closed with 1002)" \
            "refused: too many clients (3 connected, at most 3)"; do
  grep -q "^live: client [0-9]* ([0-9.:]*): $want" "$work/sim.out" || fail "no client ended with '$want'"
done
check "pat-sim's reasons: subprotocol, plain HTTP, 1009, 1002 (unmasked, bad opcode), too many clients"
stalled=$(grep -m 1 "): disconnected: not reading" "$work/sim.out") ||
  fail "the client that never read was not disconnected by the server: $(grep 'live: client' "$work/sim.out" | tail -n 8)"
dropped=$(echo "$stalled" | sed -n 's/.*dropped \([0-9]*\))$/\1/p')
[ "${dropped:-0}" -gt 0 ] || fail "the stalled client's dropped messages were not counted: $stalled"
check "never-reads: $stalled"
served=$(grep "^live: served" "$work/sim.out") || fail "no final live line"
echo "$served" | grep -q ", 0 frames not handed over$" || fail "the run's frames did not all reach the live view: $served"
echo "$served" | grep -q "dropped [1-9][0-9]* for slow clients" || fail "the drops are not in the total: $served"
check "$served"
# The log of the same run was written whole beside the live view, with the channels the live view advertised.
node "$src/tools/replay/check_mcap.mjs" "$work/step.mcap" --min-count 1 \
  --expect "/robot_description=rmpwbc.RobotDescription:1,/tf=foxglove.FrameTransforms:*,/joint_states=rmpwbc.JointStates:*,/sensors=rmpwbc.SensorFrame:*,/base_state=rmpwbc.BaseState:*,/controller/status=rmpwbc.ControllerStatus:*,/feet=rmpwbc.Feet:*,/timing=rmpwbc.Timing:*,/scene=foxglove.SceneUpdate:*" > "$work/mcap.out" 2>&1 ||
  { cat "$work/mcap.out"; fail "the run's MCAP log"; }
check "the run's MCAP log beside the live view: $(tail -n 1 "$work/mcap.out")"
node "$src/tools/replay/same_schemas.mjs" "$work/advertised.json" "$work/step.mcap" || fail "live and logged schemas differ"
check "the live view advertised the log's channels with the log's schemas"
