#!/usr/bin/env bash
# Prints the -march value of the robot computer's instruction set (x86-64-v3: AVX2, FMA, BMI1/2, LZCNT, MOVBE; the
# UP Xtreme's Core i3-8145UE) if this machine can run code built for it, else nothing (with a note on stderr).
# `make bench` uses it: the benchmarks time the firmware as it is deployed. The judge is glibc's dynamic loader,
# which lists the x86-64 levels this CPU supports (glibc 2.33 or later; Debian 12 has 2.36).
set -uo pipefail
loader=/lib64/ld-linux-x86-64.so.2
if [ -x "$loader" ] && "$loader" --help 2>/dev/null | grep -q 'x86-64-v3 (supported'; then
  echo x86-64-v3
else
  echo "robot-isa: this machine cannot run x86-64-v3 code (or its loader does not say); using the portable build" >&2
fi
