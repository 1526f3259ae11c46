#!/usr/bin/env bash
# `make package`: builds the robot's programs in <build folder> (configured by the Makefile for the robot's
# instruction set) and packs the .deb with CPack. Prints the package's path on the last line.
# Refuses, naming what is missing, when the tree has no robot executables or configuration yet.
set -euo pipefail
build=${1:?usage: build-package.sh <build folder>}
jobs=${JOBS:-2}
status=$(sed -n 's/^missing: *//p' "$build/packaging/packaging-status.txt")
if [ -n "$status" ]; then
  echo "package: this tree has no $status yet; a robot package without them would be useless (packaging/CMakeLists.txt)" >&2
  exit 1
fi
cmake --build "$build" -j "$jobs" --target pat-firmware pat-ctl
(cd "$build" && cpack -G DEB) | sed 's/^/package: /'
deb=$(ls -t "$build"/package/rmpwbc-firmware_*_amd64.deb | head -1)
echo "package: $deb"
