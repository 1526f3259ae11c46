#!/usr/bin/env bash
# A minimal Debian 12 root (debootstrap minbase + systemd + iproute2 + the C++ runtime) for the package tests,
# built once from the configured Debian mirror and kept in ~/.cache/rmpwbc-package/bookworm (or
# $RMPWBC_PACKAGE_CACHE) so later runs only copy it. About 220 MB; building it took ~3 min here.
# Prints the root's path.
set -euo pipefail
cache="${RMPWBC_PACKAGE_CACHE:-$HOME/.cache/rmpwbc-package}"
root="$cache/bookworm"
if [ ! -x "$root/lib/systemd/systemd" ]; then
  mkdir -p "$cache"
  # The mirror apt uses here: a deb822 .sources file or the one-line sources.list (a minimal root has only that one;
  # a missing file must not end the script under pipefail).
  mirror=$({ cat /etc/apt/sources.list.d/*.sources 2>/dev/null || true; } | sed -n 's/^URIs: *\(http[^ ]*debian\)$/\1/p' | head -1)
  [ -n "$mirror" ] || mirror=$({ cat /etc/apt/sources.list 2>/dev/null || true; } |
                              sed -n 's/^deb  *\(http[^ ]*debian\)  *bookworm .*/\1/p' | head -1)
  mirror=${mirror:-http://deb.debian.org/debian}
  echo "debian-root: debootstrap bookworm from $mirror into $root (once)" >&2
  rm -rf "$root.tmp"
  debootstrap --variant=minbase --include=systemd,udev,iproute2,libstdc++6,libgcc-s1,kmod bookworm "$root.tmp" \
    "$mirror" > "$cache/debootstrap.log" 2>&1 || { echo "debian-root: debootstrap failed, see $cache/debootstrap.log" >&2; exit 1; }
  rm -rf "$root.tmp/var/cache/apt/archives/"*.deb
  mv "$root.tmp" "$root"
fi
echo "$root"
