#!/usr/bin/env bash
# The soak's short version (scripts/soak.sh, `make soak` runs it for an hour): 20 s of stepping in place of
# pat-firmware against pat-sim hil paced at real time, with its MCAP log and a live Foxglove client throughout;
# every criterion of the soak must hold (RSS growth after a 5 s warm-up, zero late MPC results, zero dropped log
# records, zero control-thread allocations, the log whole and indexed, every live message valid, one client
# connected to the end). In a sanitizer build (RMPWBC_SANITIZER_BUILD, test/hil/CMakeLists.txt) the firmware runs
# several times slower: the robot is paced at half real time, so that the same criteria can hold on two cores, and the
# RSS growth is reported but not judged (ASan's quarantine keeps freed memory; docs/testing.md).
#   soak_short.sh <build-dir> <source-dir>
set -uo pipefail
build=$1 src=$2
out=$(mktemp -d /tmp/pat-soak-short.XXXXXX)
trap 'rm -rf "$out"' EXIT
pace=1 check_rss=1
if [ -n "${RMPWBC_SANITIZER_BUILD:-}" ]; then
  pace=0.5 check_rss=0
  echo "sanitizer build: paced at 0.5 of real time, RSS growth not judged (ASan's quarantine)"
fi
SOAK_SECONDS=20 SOAK_HOLD=2 SOAK_PACE=$pace SOAK_CHECK_RSS=$check_rss WARMUP_S=5 STATUS_EVERY=5 \
  "$src/scripts/soak.sh" "$build" "$out"
rc=$?
[ "$rc" -eq 0 ] && echo "PASS: soak-short" || echo "FAIL: soak-short (scripts/soak.sh exit $rc)"
exit "$rc"
