#!/usr/bin/env bash
# One command: pat-firmware (firmware/app/config/pat-robot-hil.cfg) against `pat-sim hil`, two processes talking
# over the robot's transports, in lockstep. Extra arguments go to `pat-sim hil` (e.g. --push-force 125).
#   scripts/run-hil.sh <build-dir> [pat-sim hil options]
set -euo pipefail
build=$1; shift
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p /tmp/pat-hil out/hil
"$build/sim_host/pat-sim" hil --out out/hil "$@" &
sim=$!
for _ in $(seq 100); do [ -e /tmp/pat-hil/imu ] && break; sleep 0.05; done
"$build/firmware/app/pat-firmware" --config "$src/firmware/app/config/pat-robot-hil.cfg" > out/hil/pat-firmware.out 2>&1 &
fw=$!
trap 'kill -TERM $fw 2>/dev/null' EXIT
status=0
wait $sim || status=$?
kill -TERM $fw; wait $fw || true
trap - EXIT
echo "pat-firmware's output (lifecycle, final status): out/hil/pat-firmware.out; its log: /tmp/pat-hil/pat-firmware.csv"
grep "^lifecycle:" out/hil/pat-firmware.out
exit $status
