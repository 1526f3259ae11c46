#!/usr/bin/env bash
# The replay page in headless Chromium (tools/replay/check_page.mjs): pat-sim push writes a log, pat-sim view
# serves it, the page loads it without console errors and the screenshot shows the base where the log says.
# Usage: replay_page.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/rmpwbc-replay.XXXXXX); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || fail "node not found: scripts/install-deps.sh installs it (make test does)"
[ -x /usr/bin/chromium ] || fail "/usr/bin/chromium not found: scripts/install-deps.sh installs Debian's chromium"
[ -f "$build/replay/index.html" ] || fail "$build/replay/index.html missing: build the target replay_page"
# A push hard enough to move the base: the second screenshot must show it elsewhere.
"$build/sim_host/pat-sim" push --duration 3.0 --push-force 110 --push-start 2.14 --log "$work/push.mcap" > "$work/push.out"
rc=$?; [ $rc -le 1 ] || { cat "$work/push.out"; fail "pat-sim push exit $rc"; }
node "$src/tools/replay/check_page.mjs" "$build/sim_host/pat-sim" "$work/push.mcap" "$work/shots" 1.0,2.9 ||
  fail "check_page"
