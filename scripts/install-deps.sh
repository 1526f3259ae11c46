#!/usr/bin/env bash
# Installs the Debian packages the build needs, only those missing. Safe to run repeatedly.
#   install-deps.sh            the build and the test suite
#   install-deps.sh kernel     also the kernel test bench's host tools (make kernel-test)
#   install-deps.sh package    also the packaging tools and their checks (make package, its tests)
#   install-deps.sh clang      also clang and its sanitizer and libFuzzer runtimes (make debug-test, make fuzz)
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libode-dev libtinyxml2-dev nlohmann-json3-dev
          libgtest-dev libgmock-dev libbenchmark-dev valgrind ccache libcli11-dev libzstd-dev libboost-dev)
# python3 (its minimal standard library is enough) runs the Markdown link check (test/lint/check_markdown_links.py).
packages+=(python3-minimal)
# The replay page and the log checks (tools/replay: node and npm; Chromium for the headless page test). A node
# that did not come from Debian (e.g. NodeSource's, which carries its own npm) is kept.
packages+=(chromium)
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)
for group in "$@"; do
  case "$group" in
    kernel) packages+=(qemu-system-x86 can-utils cpio bc) ;;
    package) packages+=(dpkg-dev lintian systemd debootstrap fakeroot) ;;
    clang) packages+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown group '$group' (kernel, package, clang)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
