#!/usr/bin/env bash
# `make deploy ROBOT=user@host`: copies the package to the robot computer, installs it and restarts the
# controller service. DRY_RUN=1 prints each step instead of running it. FORCE=1 restarts even when the robot is
# holding or stepping (restarting damps the joints and turns the motors off: the robot sinks or falls).
#
#   deploy.sh <package build folder> <user@host>
set -euo pipefail
build=${1:?usage: deploy.sh <package build folder> <user@host>}
robot=${2:-}
deb=$(ls -t "$build"/package/rmpwbc-firmware_*_amd64.deb 2>/dev/null | head -1 || true)
if [ -z "$deb" ]; then  # not built (a dry run): the name make package gives it
  version=$(sed -n 's/^project(rmpwbc VERSION \([0-9.]*\).*/\1/p' "$(dirname "$0")/../../CMakeLists.txt")
  deb="$build/package/rmpwbc-firmware_${version}-1_amd64.deb"
fi
if [ -z "$robot" ]; then
  echo "deploy: say where: make deploy ROBOT=user@host (DRY_RUN=1 to see the steps)" >&2
  exit 2
fi
name=$(basename "$deb")
socket=/run/pat/operator.sock
ssh_options=(-o BatchMode=yes -o ConnectTimeout=10)

step() {  # prints the step; runs it unless DRY_RUN=1
  echo "+ $*"
  if [ "${DRY_RUN:-0}" != 1 ]; then "$@"; fi
}

if [ "${DRY_RUN:-0}" != 1 ] && [ ! -f "$deb" ]; then
  echo "deploy: no package $deb (make package first)" >&2
  exit 1
fi
echo "deploy: $name to $robot$([ "${DRY_RUN:-0}" = 1 ] && echo " (dry run: nothing is executed)")"
# 1. Refuse to restart a controller that is moving the robot, unless told to.
if [ "${FORCE:-0}" != 1 ]; then
  step ssh "${ssh_options[@]}" "$robot" \
    "state=\$(sudo pat-ctl --socket $socket status 2>/dev/null | sed -n 's/^state: //p'); \
     case \"\$state\" in HOLD|STEP|ENABLE|CONNECT) echo \"deploy: the robot is in \$state; pat-ctl damp first (or FORCE=1)\" >&2; exit 1;; esac"
fi
# 2. Copy, 3. install (apt resolves the dependencies), 4. restart, 5. check.
step scp "${ssh_options[@]}" "$deb" "$robot:/tmp/$name"
step ssh "${ssh_options[@]}" "$robot" "sudo apt-get install -y --reinstall /tmp/$name && rm -f /tmp/$name"
step ssh "${ssh_options[@]}" "$robot" "sudo systemctl daemon-reload && sudo systemctl restart rmpwbc-firmware"
step ssh "${ssh_options[@]}" "$robot" "systemctl is-active rmpwbc-firmware && sudo pat-ctl --socket $socket status"
