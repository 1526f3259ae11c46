#!/usr/bin/env bash
# mc-sim refuses bad input with exit code 2 and a message that names the problem, never a crash.
# usage: check_mc_sim_refuses.sh <mc-sim>
set -u
mc=$1
status=0
expect() {  # expect <text in the message> <args...>
  local want=$1
  shift
  local out rc
  out=$("$mc" "$@" 2>&1 >/dev/null)
  rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$want" <<<"$out"; then
    echo "FAIL: mc-sim $* -> exit $rc, message: $out (wanted exit 2 and '$want')" >&2
    status=1
  fi
}
expect "rmp.kd" collision --rmp.kd -1
expect "rmp.vd" collision --rmp.vd abc
expect "cbf.slack" collision-sweep --cbf.slack maybe
expect "unknown option" collision --rmp.kdd 3
expect "held-out-seeds" collision-tune --held-out-seeds 9
expect "cannot open" collision --config /nonexistent.cfg
expect "needs a value" collision --rmp.kd
expect "unknown command" collision-tunes
[ $status -eq 0 ] && echo "mc-sim refused every bad input with exit code 2"
exit $status
