#!/bin/busybox sh
# /init of the kernel test bench (PID 1 inside QEMU). Sets up the CAN stack, runs /bench/steps/*.sh in name
# order and reports on the serial console, then powers off. The host (run.sh) reads only the marker lines:
#   KTEST step <name>: PASS | SKIP | FAIL
#   KTEST RESULT: PASS | FAIL
# A step exits 0 (pass), 77 (skip: something it needs is not built) or anything else (fail).
/bin/busybox --install -s /bin
export PATH=/opt/rmpwbc/bin:/usr/bin:/bin:/sbin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mkdir -p /dev/pts
mount -t devpts devpts /dev/pts   # pseudo-terminals: pat-motor-emulator's IMU
mount -t tmpfs tmpfs /tmp
mount -t tmpfs tmpfs /run
ip link set lo up

finish() {
  echo "KTEST RESULT: $1"
  sync
  poweroff -f
}

echo "KTEST kernel: $(uname -r) $(uname -v)"
for module in $(cat /etc/bench-modules); do
  insmod "$module" || { echo "KTEST setup: insmod $module failed"; finish FAIL; }
done
if ! ip link add dev vcan0 type vcan || ! ip link set vcan0 up; then
  echo "KTEST setup: cannot create vcan0"
  finish FAIL
fi
echo "KTEST setup: modules loaded ($(wc -l < /etc/bench-modules)), vcan0 up"

# ktest.only=<pattern> on the kernel command line runs only the steps whose file name contains it.
only=$(sed -n 's/.*ktest\.only=\([^ ]*\).*/\1/p' /proc/cmdline)
result=PASS
for step in /bench/steps/*.sh; do
  name=$(basename "$step" .sh)
  case "$name" in *"$only"*) ;; *) continue ;; esac
  echo "KTEST step $name: start"
  ( cd /tmp && sh "$step" )
  status=$?
  case $status in
    0) echo "KTEST step $name: PASS" ;;
    77) echo "KTEST step $name: SKIP" ;;
    *) echo "KTEST step $name: FAIL (exit $status)"; result=FAIL ;;
  esac
done
finish $result
