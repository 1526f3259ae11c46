#!/usr/bin/env bash
# Builds the kernel test bench's initramfs from the cached Debian packages (fetch-debs.sh) and the project's
# binaries, and prints the kernel image's path on stdout.
#
#   build-initramfs.sh <cache> <work folder> <output.cpio.gz> [binary ...]
#
# Contents: busybox-static (the shell and tools, /init below), can-utils, chrt, the CAN kernel modules needed for vcan
# and raw sockets and the input modules evdev and uinput (the gamepad step), with their dependencies (from
# modules.dep), the given project binaries in /opt/rmpwbc/bin with
# the shared libraries `ldd` names, the bench's steps (steps/*.sh, run in name order by init.sh) and the files in
# $KTEST_DATA (in /bench/data).
set -euo pipefail
cache=$1
work=$2
output=$3
shift 3
here="$(cd "$(dirname "$0")" && pwd)"

kernel_deb=$(ls "$cache"/linux-image-*-rt-amd64_*.deb | sort -V | tail -1)
kernel_version=$(basename "$kernel_deb" | sed -E 's/^linux-image-(.*)_.*_amd64\.deb$/\1/')
# The kernel unpacked once per version, with modules.dep generated (the .deb ships none: its postinst runs
# depmod). Kept in the cache, next to the .deb it came from.
kernel_root="$cache/unpacked-$kernel_version"
if [ ! -f "$kernel_root/lib/modules/$kernel_version/modules.dep" ]; then
  rm -rf "$kernel_root" "$cache/busybox-unpacked"
  echo "build-initramfs: unpacking $(basename "$kernel_deb")" >&2
  dpkg-deb -x "$kernel_deb" "$kernel_root.tmp"
  dpkg-deb -x "$(ls "$cache"/busybox-static_*.deb | tail -1)" "$cache/busybox-unpacked"
  "$cache/busybox-unpacked/bin/busybox" depmod -b "$kernel_root.tmp" "$kernel_version"
  mv "$kernel_root.tmp" "$kernel_root"
fi

root="$work/root"
rm -rf "$root"
mkdir -p "$root"/{bin,sbin,dev,proc,sys,tmp,run,etc,usr/bin,opt/rmpwbc/bin,bench/steps,lib/modules/"$kernel_version"}
dpkg-deb -x "$(ls "$cache"/busybox-static_*.deb | tail -1)" "$work/busybox"
cp "$work/busybox/bin/busybox" "$root/bin/busybox"
dpkg-deb -x "$(ls "$cache"/can-utils_*.deb | tail -1)" "$work/can-utils"
cp "$work/can-utils/usr/bin/"* "$root/usr/bin/"
# chrt (util-linux, Essential in Debian, so on every build machine): busybox has none, and the bench's candump
# runs at a real-time priority (steps/50-firmware.sh).
cp /usr/bin/chrt "$root/usr/bin/"

# Modules in load order: each one's dependencies (modules.dep lists them, nearest first) before it.
modules_dir="$kernel_root/lib/modules/$kernel_version"
declare -A loaded=()
order=()
add_module() {  # $1: path relative to the modules folder
  local module=$1 dependency
  [ -n "${loaded[$module]:-}" ] && return
  local line
  line=$(grep -E "^${module}:" "$modules_dir/modules.dep") || { echo "build-initramfs: $module not in modules.dep" >&2; exit 1; }
  for dependency in ${line#*:}; do add_module "$dependency"; done
  loaded[$module]=1
  order+=("$module")
}
# The input modules for the gamepad step: evdev (/dev/input/event*) and uinput (/dev/uinput, the virtual pad).
for name in can can-raw can-dev vcan evdev uinput; do
  add_module "$(grep -oE "^[^:]*/${name}\.ko(\.[a-z]+)?:" "$modules_dir/modules.dep" | tr -d :)"
done
for module in "${order[@]}"; do
  mkdir -p "$root/lib/modules/$kernel_version/$(dirname "$module")"
  cp "$modules_dir/$module" "$root/lib/modules/$kernel_version/$module"
  echo "/lib/modules/$kernel_version/$module" >> "$root/etc/bench-modules"
done

# Project binaries and every shared library they (and can-utils) load, at the same paths as on this machine
# (the bench's userland is this Debian 12's; the kernel is the robot's).
copy_libraries() {
  local library
  for library in $(ldd "$1" 2>/dev/null | grep -oE '/[^ ]+' | sort -u); do
    [ -e "$root$library" ] && continue
    mkdir -p "$root$(dirname "$library")"
    cp -L "$library" "$root$library"
  done
}
for binary in "$@"; do
  cp "$binary" "$root/opt/rmpwbc/bin/"
  copy_libraries "$binary"
done
for binary in "$root"/usr/bin/*; do copy_libraries "$binary"; done

cp "$here/init.sh" "$root/init"
cp "$here"/steps/*.sh "$root/bench/steps/"
# Files the steps read (KTEST_DATA: the robot configuration rewritten for the bench, by run.sh).
mkdir -p "$root/bench/data"
[ -n "${KTEST_DATA:-}" ] && cp -r "$KTEST_DATA"/. "$root/bench/data/"
chmod +x "$root/init" "$root"/bench/steps/*.sh
(cd "$root" && find . | cpio --quiet -o -H newc | gzip -1) > "$output"
echo "build-initramfs: $(du -h "$output" | cut -f1) initramfs, kernel $kernel_version, modules: ${order[*]}" >&2
echo "$kernel_root/boot/vmlinuz-$kernel_version"
