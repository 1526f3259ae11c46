#!/usr/bin/env bash
# Crash safety of the run logs and pat-log, with the independent reader @mcap/core (tools/replay/check_cuts.mjs,
# check_mcap.mjs):
#   1. pat-log info on a complete pat-sim log;
#   2. that log cut at 50 seeded random offsets: every cut file reads back its complete chunks, and pat-log recover
#      makes an indexed file that holds every one of their messages;
#   3. pat-sim killed with SIGKILL after about a second of wall time: the log reads back and recovers;
#   4. a full disk (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG): pat-sim reports the stopped log and
#      the lost messages without crashing, and what reached the disk recovers;
#   5. pat-log's errors: missing file, not MCAP, OUT = IN, OUT exists, usage.
# Usage: mcap_recover.sh PAT_SIM PAT_LOG SOURCE_DIR
set -uo pipefail
sim=$1; patlog=$2; src=$3
work=$(mktemp -d /tmp/rmpwbc-mcap-recover.XXXXXX); sim_pid=""
trap '[ -n "$sim_pid" ] && kill -KILL "$sim_pid" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok: $*"; }
command -v node >/dev/null || fail "node not found: scripts/install-deps.sh installs it (make test does)"
[ -f "$src/tools/replay/node_modules/fzstd/package.json" ] || fail "tools/replay/node_modules missing: build the target replay_page (npm ci)"
[ -x "$sim" ] || fail "$sim missing: build the target pat-sim"
[ -x "$patlog" ] || fail "$patlog missing: build the target pat-log"
check_mcap() { node "$src/tools/replay/check_mcap.mjs" "$@" > "$work/check.out" 2>&1 || { cat "$work/check.out"; fail "check_mcap $1"; }; tail -n 1 "$work/check.out"; }

# 1. A complete log and what pat-log says about it.
"$sim" step --duration 1 --log "$work/step.mcap" > "$work/step.out" || { cat "$work/step.out"; fail "pat-sim step"; }
"$patlog" info "$work/step.mcap" > "$work/info.out" || { cat "$work/info.out"; fail "pat-log info"; }
for line in "state: complete, indexed" "time: 0.000000 .. 1.000000 s" "/tf \[foxglove.FrameTransforms, json\]: 500 messages" \
            "/scene \[foxglove.SceneUpdate, json\]: 100 messages" "messages: 3601" "compression ratio [5-9]\."; do
  grep -q "$line" "$work/info.out" || { cat "$work/info.out"; fail "pat-log info lacks '$line'"; }
done
ok "pat-log info: $(grep -E '^(chunks|records):' "$work/info.out" | tr '\n' ' ')"

# 2. Fifty cuts.
mkdir -p "$work/cuts"
node "$src/tools/replay/check_cuts.mjs" cuts "$work/step.mcap" "$patlog" "$work/cuts" 20261224 50 || fail "cut files"
rm -rf "$work/cuts"

# 3. SIGKILL mid-run: a 20 s run killed after about 1 s of wall time.
"$sim" step --duration 20 --log "$work/killed.mcap" > "$work/killed.out" 2>&1 &
sim_pid=$!
sleep 1
kill -KILL "$sim_pid"; { wait "$sim_pid"; } 2>/dev/null; rc=$?; sim_pid=""
[ "$rc" -eq 137 ] || fail "pat-sim was not killed (exit $rc): $(cat "$work/killed.out")"
"$patlog" info "$work/killed.mcap" > "$work/killed_info.out" || fail "pat-log info on the killed log: $(cat "$work/killed_info.out")"
grep -q "^state: cut: " "$work/killed_info.out" || { cat "$work/killed_info.out"; fail "pat-log info does not say the killed log is cut"; }
ok "killed log: $(grep '^state:' "$work/killed_info.out")"
"$patlog" recover "$work/killed.mcap" "$work/killed_recovered.mcap" > "$work/recover.out" 2>&1 ||
  { cat "$work/recover.out"; fail "pat-log recover on the killed log"; }
ok "pat-log recover: $(tr '\n' ' ' < "$work/recover.out")"
node "$src/tools/replay/check_cuts.mjs" killed "$work/killed.mcap" "$work/killed_recovered.mcap" || fail "killed log"

# 4. A full disk: the file may not grow past 600 KiB (the header, the schemas and two or three chunks).
( trap '' XFSZ; ulimit -f 600; exec "$sim" step --duration 5 --log "$work/full.mcap" ) > "$work/full.out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$work/full.out"; fail "pat-sim on a full disk exited $rc (expected 2: a reported error, no crash)"; }
grep -q "File too large (logging stopped); [0-9]* messages lost, [1-9][0-9]* in the file" "$work/full.out" ||
  { cat "$work/full.out"; fail "pat-sim does not report the stopped log"; }
size=$(stat -c %s "$work/full.mcap"); [ "$size" -le 614400 ] || fail "the log grew past the limit: $size bytes"
ok "full disk: $(grep -o 'mcap .*' "$work/full.out")"
in_file=$(sed -n 's/.* \([0-9]*\) in the file.*/\1/p' "$work/full.out")
"$patlog" recover "$work/full.mcap" "$work/full_recovered.mcap" > "$work/full_recover.out" 2>&1 ||
  { cat "$work/full_recover.out"; fail "pat-log recover on the full-disk log"; }
grep -q "wrote .*: $in_file messages" "$work/full_recover.out" ||
  { cat "$work/full_recover.out"; fail "the recovered full-disk log does not hold the $in_file messages pat-sim wrote"; }
check_mcap "$work/full_recovered.mcap" --min-count 1

# 5. pat-log's errors: exit 1 with the reason for unusable files, 2 for usage.
expect() {  # $1: exit code, $2: text the output must contain, then the pat-log arguments
  local code=$1 text=$2; shift 2
  out=$("$patlog" "$@" 2>&1); rc=$?
  [ "$rc" -eq "$code" ] || fail "pat-log $*: exit $rc (expected $code): $out"
  echo "$out" | grep -qF -- "$text" || fail "pat-log $*: the message lacks '$text': $out"
  ok "pat-log $* -> $(echo "$out" | head -n 1)"
}
expect 1 "no such file" recover "$work/none.mcap" "$work/x.mcap"
expect 1 "not an MCAP file" recover "$src/test/log/mcap_recover.sh" "$work/x.mcap"
expect 1 "is the input" recover "$work/step.mcap" "$work/step.mcap"
expect 1 "exists" recover "$work/killed.mcap" "$work/step.mcap"
expect 0 "wrote $work/step.mcap" recover --force "$work/killed.mcap" "$work/step.mcap"
expect 1 "No such file" info "$work/none.mcap"
expect 1 "not an MCAP file" info "$src/test/log/mcap_recover.sh"
expect 2 "" recover "$work/killed.mcap"
expect 2 "" frobnicate
expect 2 "" recover --compression lz5 "$work/killed.mcap" "$work/y.mcap"
[ ! -e "$work/x.mcap" ] && [ ! -e "$work/y.mcap" ] || fail "a refused recovery left an output file"
echo "OK: cut, killed and full-disk logs read back and recover"
