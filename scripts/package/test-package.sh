#!/usr/bin/env bash
# `make package-test`: checks the robot package as a robot computer would see it.
#   1. the package: `make package`'s (build-package/) when the tree has the robot executables; otherwise a
#      stand-in package built and repacked here, in this test's temporary folder only (stand-in pat-firmware,
#      pat-ctl and pat-robot.cfg: shell scripts and a two-line file), never in build-package/;
#   2. dpkg-deb -c lists the expected files; the unit says LimitRTPRIO, LimitMEMLOCK=infinity, CPUAffinity,
#      Restart=no; the conffiles are the files under /etc; the programs are built for x86-64-v3 (AVX2 code);
#   3. lintian: no error or warning (the remaining overrides are explained in packaging/debian/lintian-overrides);
#   4. it installs with dpkg -i in a Debian 12 root (debootstrap, cached) and `systemd-analyze verify` passes on
#      its units there;
#   5. that root boots under QEMU with systemd as PID 1 (boot-root.sh): the service starts (can0 a vcan),
#      runs with its limits, and stops cleanly.
# Needs root (chroot, debootstrap), the package tools (install-deps.sh package) and, for 5, the kernel bench's
# cached kernel (fetched here if missing) and qemu-system-x86.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source_dir="$(cd "$here/../.." && pwd)"
build=${1:-build-package}
march=${2:-x86-64-v3}
work=$(mktemp -d /tmp/rmpwbc-package-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # check <description> <command...>
  if "${@:2}"; then echo "package-test: ok   $1"; else echo "package-test: FAIL $1"; failures=$((failures + 1)); fi
}
cmake_flags=(-DCMAKE_BUILD_TYPE=Release -DRMPWBC_MARCH="$march" -DRMPWBC_BUILD_TESTS=OFF -DRMPWBC_BUILD_BENCHMARKS=OFF
             -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON)
command -v ccache >/dev/null && cmake_flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# 1. The package.
cmake -S "$source_dir" -B "$build" "${cmake_flags[@]}" >/dev/null
missing=$(sed -n 's/^missing: *//p' "$build/packaging/packaging-status.txt")
if [ -z "$missing" ]; then
  mode=real
  deb=$("$here/build-package.sh" "$build" | tail -1 | sed 's/^package: //')
else
  mode=stand-in
  echo "package-test: this tree has no $missing: testing the packaging with stand-ins (in $work only)"
  cmake -S "$source_dir" -B "$work/build" "${cmake_flags[@]}" >/dev/null
  (cd "$work/build" && cpack -G DEB >/dev/null)  # into $work/build/package (CPACK_OUTPUT_FILE_PREFIX)
  dpkg-deb -R "$work"/build/package/rmpwbc-firmware_*_amd64.deb "$work/tree"
  mkdir -p "$work/tree/usr/bin"
  cat > "$work/tree/usr/bin/pat-firmware" <<'STANDIN'
#!/bin/sh
# STAND-IN for the package test only: a daemon that reads its configuration and stops on SIGTERM.
[ "$1" = --config ] && [ -r "$2" ] || { echo "pat-firmware stand-in: --config <file> missing" >&2; exit 2; }
trap 'echo "pat-firmware stand-in: SIGTERM, stopping"; exit 0' TERM
echo "pat-firmware stand-in: running with $2"
while :; do sleep 1; done
STANDIN
  printf '#!/bin/sh\n# STAND-IN for the package test only.\necho "state: OFF"\n' > "$work/tree/usr/bin/pat-ctl"
  chmod 755 "$work/tree/usr/bin/pat-firmware" "$work/tree/usr/bin/pat-ctl"
  printf '[can]\nbus = socketcan:can0\n[operator]\nsocket = /run/pat/operator.sock\n[controller]\nconfig = /etc/rmpwbc/pat.cfg\n' \
    > "$work/tree/etc/rmpwbc/pat-robot.cfg"
  echo /etc/rmpwbc/pat-robot.cfg >> "$work/tree/DEBIAN/conffiles"
  (cd "$work/tree" && find . -type f ! -path './DEBIAN/*' -printf '%P\0' | sort -z | xargs -0 md5sum > DEBIAN/md5sums)
  deb="$work/$(basename "$work"/build/package/rmpwbc-firmware_*_amd64.deb)"
  dpkg-deb --root-owner-group -b "$work/tree" "$deb" >/dev/null
fi
echo "package-test: $mode package $deb"

# 2. Contents.
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' > "$work/contents"
for file in /usr/bin/pat-firmware /usr/bin/pat-ctl /etc/rmpwbc/pat-robot.cfg /etc/rmpwbc/pat.cfg \
            /lib/systemd/system/rmpwbc-firmware.service /lib/systemd/system/rmpwbc-can@.service \
            /usr/share/doc/rmpwbc-firmware/copyright /usr/share/doc/rmpwbc-firmware/changelog.Debian.gz \
            /usr/share/doc/rmpwbc-firmware/README.Debian; do
  check "dpkg-deb -c lists $file" grep -qx "$file" "$work/contents"
done
dpkg-deb -x "$deb" "$work/x"
dpkg-deb -e "$deb" "$work/control"
unit="$work/x/lib/systemd/system/rmpwbc-firmware.service"
for line in LimitRTPRIO=90 LimitMEMLOCK=infinity "CPUAffinity=1 2" Restart=no LogsDirectory=pat \
            "ExecStart=/usr/bin/pat-firmware --config /etc/rmpwbc/pat-robot.cfg"; do
  check "unit has $line" grep -qx "$line" "$unit"
done
check "can unit sets 1 Mbit/s" grep -q 'bitrate 1000000' "$work/x/lib/systemd/system/rmpwbc-can@.service"
check "can unit restarts a bus-off controller after 100 ms (the firmware's retried off sequence needs the bus back)" grep -q 'restart-ms 100' "$work/x/lib/systemd/system/rmpwbc-can@.service"
check "conffiles are the files under /etc" \
  diff <(sort "$work/control/conffiles") <(grep '^/etc/.*[^/]$' "$work/contents" | sort)
check "installed robot configuration names /etc/rmpwbc/pat.cfg" \
  grep -Eq '^config[[:space:]]*=[[:space:]]*/etc/rmpwbc/pat.cfg' "$work/x/etc/rmpwbc/pat-robot.cfg"
if [ "$mode" = real ]; then
  # x86-64-v3 code uses the 256-bit AVX registers somewhere in the controller's arithmetic.
  check "pat-firmware has AVX2 (x86-64-v3) code" sh -c "objdump -d '$work/x/usr/bin/pat-firmware' | grep -q ymm"
fi

# 3. lintian.
lintian --allow-root --tag-display-limit 0 "$deb" > "$work/lintian.txt" 2>&1 || true
sed 's/^/  lintian: /' "$work/lintian.txt"
check "lintian: no errors or warnings" sh -c "! grep -qE '^(E|W): ' '$work/lintian.txt'"

# 4. Install in a Debian 12 root; verify the units there.
debian_root=$("$here/debian-root.sh")
root="$work/root"
cp -a "$debian_root" "$root"
cp "$deb" "$root/tmp/"
check "dpkg -i in a Debian 12 root" chroot "$root" dpkg -i "/tmp/$(basename "$deb")"
check "dpkg reports it installed" sh -c "chroot '$root' dpkg-query -W -f='\${Status}' rmpwbc-firmware | grep -q 'install ok installed'"
verify() { chroot "$root" systemd-analyze verify rmpwbc-firmware.service rmpwbc-can@can0.service > "$work/verify.txt" 2>&1 && ! [ -s "$work/verify.txt" ]; }
check "systemd-analyze verify rmpwbc-firmware.service rmpwbc-can@can0.service" verify
sed 's/^/  verify: /' "$work/verify.txt"

# 5. Boot it and start the service.
# The real firmware needs its IMU device: the bench's emulator provides one (test-only, from the portable build).
emulator=""
[ "$mode" = real ] && [ -x "$source_dir/build/sim_host/pat-motor-emulator" ] && \
  emulator="$source_dir/build/sim_host/pat-motor-emulator"
check "the service starts and stops under systemd (QEMU boot of the Debian root)" \
  "$here/boot-root.sh" "$root" "$work/boot" "$mode" $emulator

if [ $failures -ne 0 ]; then
  echo "package-test: FAIL ($failures checks failed)"
  exit 1
fi
echo "package-test: PASS ($mode package)"
