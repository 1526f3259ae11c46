#!/usr/bin/env bash
# Part of the package test: boots a Debian 12 root that has the package installed, under QEMU with the kernel
# bench's PREEMPT_RT kernel and systemd as PID 1 (the whole root as the initramfs), and checks in there that
# rmpwbc-firmware.service starts (after rmpwbc-can@can0), runs with the unit's limits and stops cleanly.
# can0 is a vcan here, so a test-only drop-in replaces the bit-rate step (a vcan has no bit rate); nothing of
# this is in the package.
#
# The real firmware refuses to start without its IMU device: given pat-motor-emulator (4th argument), a test-only
# unit runs it on can0 with its IMU pty linked at the configuration's device (/dev/ttyACM0).
#
#   boot-root.sh <root with the package installed> <work folder> <real|stand-in> [pat-motor-emulator]
set -euo pipefail
root=$1
work=$2
mode=$3
emulator=${4:-}
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$work"

cache=$("$here/../kernel-test/fetch-debs.sh")
kernel_deb=$(ls "$cache"/linux-image-*-rt-amd64_*.deb | sort -V | tail -1)
version=$(basename "$kernel_deb" | sed -E 's/^linux-image-(.*)_.*_amd64\.deb$/\1/')
kernel_root="$cache/unpacked-$version"
[ -d "$kernel_root" ] || dpkg-deb -x "$kernel_deb" "$kernel_root"
# The CAN modules, found by systemd-modules-load through modules.dep (depmod of the root's kmod).
for module in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  mkdir -p "$root/lib/modules/$version/kernel/$(dirname "$module")"
  cp "$kernel_root/lib/modules/$version/kernel/$module" "$root/lib/modules/$version/kernel/$module"
done
chroot "$root" depmod "$version" 2>/dev/null  # (no modules.order: only four modules are copied)
printf 'can-raw\nvcan\n' > "$root/etc/modules-load.d/rmpwbc-bench.conf"

cat > "$root/etc/systemd/system/rmpwbc-bench-can0.service" <<'UNIT'
# Bench only: can0 as a virtual CAN interface.
[Unit]
DefaultDependencies=no
After=systemd-modules-load.service
Before=rmpwbc-can@can0.service
[Service]
Type=oneshot
RemainAfterExit=yes
ExecStart=/sbin/ip link add dev can0 type vcan
[Install]
WantedBy=multi-user.target
UNIT
mkdir -p "$root/etc/systemd/system/rmpwbc-can@.service.d"
cat > "$root/etc/systemd/system/rmpwbc-can@.service.d/bench-vcan.conf" <<'UNIT'
# Bench only: a vcan has no bit rate to set.
[Service]
ExecStart=
ExecStart=/sbin/ip link set %i up
UNIT
if [ -n "$emulator" ]; then
  cp "$emulator" "$root/usr/local/bin/pat-motor-emulator"
  cat > "$root/etc/systemd/system/rmpwbc-bench-motors.service" <<'UNIT'
# Bench only: the robot's motors and IMU, emulated.
[Unit]
After=rmpwbc-bench-can0.service
[Service]
ExecStart=/usr/local/bin/pat-motor-emulator --interface can0 --physics-rate 2000 --imu-pty /dev/ttyACM0
UNIT
fi
cat > "$root/usr/local/bin/rmpwbc-bench-check" <<SCRIPT
#!/bin/sh
# Bench only: start the robot service, look at it, stop it, report on the console, power off.
result=PASS
say() { echo "PKGTEST \$*"; }
fail() { say "FAIL: \$*"; result=FAIL; }
[ -f /etc/systemd/system/rmpwbc-bench-motors.service ] && systemctl start rmpwbc-bench-motors.service && sleep 1
systemctl start rmpwbc-firmware.service || fail "systemctl start failed"
sleep 3
state=\$(systemctl is-active rmpwbc-firmware.service)
say "rmpwbc-firmware.service: \$state"
[ "\$state" = active ] || fail "service not active"
say "can0: \$(ip -o link show can0 | grep -o 'state [A-Z]*\|<[^>]*>' | tr '\n' ' ')"
ip -o link show can0 | grep -q '<[^>]*UP' || fail "can0 not up"
pid=\$(systemctl show -p MainPID --value rmpwbc-firmware.service)
say "limits of pid \$pid: \$(grep -E 'Max (realtime priority|locked memory)' /proc/\$pid/limits | tr -s ' ' | tr '\n' ';')"
grep -Eq 'Max realtime priority +90 +90' /proc/\$pid/limits || fail "LimitRTPRIO not applied"
grep -Eq 'Max locked memory +unlimited +unlimited' /proc/\$pid/limits || fail "LimitMEMLOCK not applied"
# The unit's affinity, and every thread of the process inside it (the firmware pins its own threads within it).
say "unit: \$(systemctl show -p CPUAffinity rmpwbc-firmware.service)"
[ "\$(systemctl show -p CPUAffinity --value rmpwbc-firmware.service)" = 1-2 ] || fail "CPUAffinity not applied"
for task in /proc/\$pid/task/*; do
  allowed=\$(grep Cpus_allowed_list \$task/status | tr -d ' \t' | cut -d: -f2)
  say "thread \$(basename \$task) cpus: \$allowed"
  case "\$allowed" in 1|2|1-2) ;; *) fail "a thread runs outside CPUs 1-2: \$allowed" ;; esac
done
if [ "$mode" = real ]; then
  status=\$(pat-ctl --socket /run/pat/operator.sock status)
  echo "\$status" | sed 's/^/PKGTEST pat-ctl: /'
  echo "\$status" | grep -q '^state: OFF' || fail "pat-ctl status does not say state: OFF"
fi
systemctl stop rmpwbc-firmware.service
say "after stop: \$(systemctl show -p ActiveState -p Result -p ExecMainStatus rmpwbc-firmware.service | tr '\n' ' ')"
[ "\$(systemctl show -p Result --value rmpwbc-firmware.service)" = success ] || fail "did not stop cleanly"
journalctl -u rmpwbc-firmware.service --no-pager | tail -5 | sed 's/^/PKGTEST journal: /'
say "RESULT: \$result"
systemctl poweroff --force --force
SCRIPT
chmod 755 "$root/usr/local/bin/rmpwbc-bench-check"
cat > "$root/etc/systemd/system/rmpwbc-bench-check.service" <<'UNIT'
# Bench only.
[Unit]
After=multi-user.target
[Service]
Type=oneshot
ExecStart=/usr/local/bin/rmpwbc-bench-check
StandardOutput=tty
StandardError=tty
TTYPath=/dev/ttyS0
[Install]
WantedBy=multi-user.target
UNIT
chroot "$root" systemctl enable rmpwbc-bench-can0.service rmpwbc-bench-check.service >/dev/null 2>&1
# No login prompts or network waits in the way.
chroot "$root" systemctl mask getty@tty1.service serial-getty@ttyS0.service systemd-networkd-wait-online.service \
  >/dev/null 2>&1 || true
rm -rf "$root"/usr/share/{doc,man,info,locale} "$root"/var/cache/apt/*.bin
ln -sf /lib/systemd/systemd "$root/init"
(cd "$root" && find . | cpio --quiet -o -H newc | gzip -1) > "$work/root.cpio.gz"
echo "boot-root: booting the Debian root ($(du -h "$work/root.cpio.gz" | cut -f1) initramfs) with systemd"
set +e
# Four CPUs as on the robot (the unit pins the controller to 1 and 2).
timeout --kill-after=5 240 qemu-system-x86_64 -accel tcg -cpu max -smp 4 -m 1536 -nographic -no-reboot -nodefaults \
  -serial stdio -kernel "$kernel_root/boot/vmlinuz-$version" -initrd "$work/root.cpio.gz" \
  -append "console=ttyS0 panic=-1 rdinit=/init systemd.show_status=0 quiet loglevel=3" \
  < /dev/null > "$work/console.log" 2>&1
set -e
sed -e 's/\r//g' -e 's/\x1b\[[0-9;?]*[a-zA-Z]//g' -e 's/\x1bc//g' "$work/console.log" > "$work/console.txt"
grep '^PKGTEST' "$work/console.txt" | sed 's/^PKGTEST /  boot: /'
grep -q '^PKGTEST RESULT: PASS' "$work/console.txt" || { tail -40 "$work/console.txt"; exit 1; }
