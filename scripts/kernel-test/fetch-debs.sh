#!/usr/bin/env bash
# Downloads (once) the Debian packages the kernel test bench boots: the PREEMPT_RT kernel, busybox-static and
# can-utils. They are kept in a cache outside the build folders (default ~/.cache/rmpwbc-kernel, or
# $RMPWBC_KERNEL_CACHE) so that `make clean` and repeated runs do not download them again (~100 MB).
# Prints the cache folder on stdout; progress on stderr.
set -euo pipefail
cache="${RMPWBC_KERNEL_CACHE:-$HOME/.cache/rmpwbc-kernel}"
mkdir -p "$cache"
cd "$cache"

# linux-image-rt-amd64 is a meta package: resolve it to the versioned kernel it depends on, as apt would.
kernel_package=$(apt-cache depends linux-image-rt-amd64 2>/dev/null |
                 awk '/Depends: linux-image-[0-9].*-rt-amd64/ {print $2; exit}')
if [ -z "$kernel_package" ]; then
  # Offline and no package lists: fall back to whatever kernel is already in the cache.
  kernel_package=$(ls linux-image-*-rt-amd64_*.deb 2>/dev/null | sed 's/_.*//' | sort -V | tail -1 || true)
fi
if [ -z "$kernel_package" ]; then
  echo "fetch-debs: cannot resolve linux-image-rt-amd64 (run apt-get update, or check the Debian mirror)" >&2
  exit 1
fi

for package in "$kernel_package" busybox-static can-utils; do
  if ls "${package}"_*.deb >/dev/null 2>&1; then continue; fi
  echo "fetch-debs: downloading $package into $cache" >&2
  # As root, apt's download sandbox user cannot write into a folder under /root: download as root, quietly.
  if ! apt-get download -q -o APT::Sandbox::User="$(id -un)" "$package" >&2; then
    echo "fetch-debs: apt-get download $package failed (network? apt-get update?)" >&2
    exit 1
  fi
done
echo "$cache"
