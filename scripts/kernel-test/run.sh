#!/usr/bin/env bash
# The kernel test bench (`make kernel-test`): boots Debian's PREEMPT_RT kernel under qemu-system-x86_64 (software
# emulation, TCG) with an initramfs holding the project's binaries from <build folder>, can-utils and busybox,
# runs the steps in steps/ inside (init.sh) and exits 0 only if the guest reported PASS.
#
#   run.sh [build folder]            (default: build)
#   KTEST_ONLY=<pattern> run.sh      only the steps whose name contains the pattern
#   KTEST_TIMEOUT=<seconds>          QEMU is killed after this long (default 300; a loaded 2-core host slows software emulation 2-3x): the bench never hangs
#
# The guest's console goes to <build>/kernel-test/console.log (and to stdout when KTEST_VERBOSE=1).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build=$(realpath "${1:-build}")
timeout_s=${KTEST_TIMEOUT:-300}
work="$build/kernel-test"
mkdir -p "$work"

binaries=()
for relative in test/hal/test_socketcan test/hal/test_candump_log sim_host/pat-motor-emulator firmware/app/pat-firmware \
                firmware/app/pat-ctl test/hal/uinput_gamepad; do
  if [ -x "$build/$relative" ]; then
    binaries+=("$build/$relative")
  else
    echo "kernel-test: $relative not built; the steps that need it will skip"
  fi
done

# The bench's copies of the robot's configuration (bench-robot-config.awk: vcan0, the emulator's IMU pty, ...).
data="$work/data"
rm -rf "$data"
mkdir -p "$data"
source_dir="$(cd "$here/../.." && pwd)"
if [ -f "$source_dir/firmware/app/config/pat-robot.cfg" ]; then
  awk -f "$here/bench-robot-config.awk" "$source_dir/firmware/app/config/pat-robot.cfg" > "$data/pat-robot.cfg"
fi
cp "$source_dir/sim_host/config/pat.cfg" "$data/pat.cfg"

started=$(date +%s.%N)
cache=$("$here/fetch-debs.sh")
kernel=$(KTEST_DATA="$data" "$here/build-initramfs.sh" "$cache" "$work" "$work/initramfs.cpio.gz" "${binaries[@]}")

append="console=ttyS0 panic=-1 quiet loglevel=3"
[ -n "${KTEST_ONLY:-}" ] && append+=" ktest.only=$KTEST_ONLY"
echo "kernel-test: booting $(basename "$kernel") under QEMU (TCG), timeout ${timeout_s} s"
set +e
# -no-reboot with panic=-1: a kernel panic ends QEMU instead of looping; timeout kills a guest that hangs.
timeout --kill-after=5 "$timeout_s" qemu-system-x86_64 -accel tcg -cpu max -smp 2 -m 768 -nographic -no-reboot \
  -nodefaults -serial stdio -kernel "$kernel" -initrd "$work/initramfs.cpio.gz" -append "$append" \
  < /dev/null > "$work/console.log" 2>&1
qemu_status=$?
set -e
# Plain text: no carriage returns, no terminal escapes from the firmware (SeaBIOS clears the screen).
sed -e 's/\r//g' -e 's/\x1b\[[0-9;?]*[a-zA-Z]//g' -e 's/\x1bc//g' "$work/console.log" > "$work/console.txt"
if [ "${KTEST_VERBOSE:-0}" = 1 ]; then cat "$work/console.txt"; else grep '^KTEST' "$work/console.txt" || true; fi
elapsed=$(echo "$(date +%s.%N) - $started" | bc)
if [ $qemu_status -eq 124 ] || [ $qemu_status -eq 137 ]; then
  echo "kernel-test: FAIL: QEMU killed after ${timeout_s} s (console: $work/console.txt)"
  exit 1
fi
if grep -q '^KTEST RESULT: PASS' "$work/console.txt"; then
  printf 'kernel-test: PASS in %.1f s (console: %s)\n' "$elapsed" "$work/console.txt"
  exit 0
fi
echo "kernel-test: FAIL (QEMU exit $qemu_status; console: $work/console.txt)"
grep -B30 '^KTEST step .*: FAIL' "$work/console.txt" | tail -60 || true
exit 1
