#!/usr/bin/env bash
# The README's main command (after `make build`): runs the default simulation and says where its results are.
set -euo pipefail
build=${1:-build}
out=${RMPWBC_DEMO_OUT:-out/demo}
mkdir -p "$out"
echo "== pat-sim stand: Pat balances in double support and takes a 20 N lateral push for 20 ms at t = 3 s"
"$build/sim_host/app/pat-sim" stand --duration 10 --push-force 20 --push-direction 90 --push-start 3 --out "$out"
echo "results: $out/ (stand.csv time series, stand.json summary, stand.svg figure)"
