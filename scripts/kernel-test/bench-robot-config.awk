# How the kernel bench turns the robot's default configuration (firmware/app/config/pat-robot.cfg, INI-style:
# "[section]" then "key = value  # comment") into the bench's (/bench/data/pat-robot.cfg). Only the values that
# must differ on the bench are replaced; every other line is copied. Add a line to `bench` when the robot
# configuration gains such a key.
BEGIN {
  bench["can.bus"] = "socketcan:vcan0"                 # the bench's virtual CAN interface
  bench["can"] = "socketcan:vcan0"                     # (a flat `can = ...` key, if the file has one)
  bench["imu.device"] = "/run/pat-bench/imu"           # pat-motor-emulator --imu-pty links its pty here
  bench["mocap.required"] = "false"                    # no motion capture on the bench
  bench["realtime.control_cpu"] = "1"                  # QEMU has CPUs 0 and 1
  bench["realtime.mpc_cpu"] = "0"
  bench["log.path"] = "/tmp/pat-firmware.csv"
  # Software emulation (TCG) runs the firmware 10-50x slower than the robot's CPU and shares two host cores: the
  # bench checks function, not timing, so it gives the stale-motor and stale-IMU detectors more slack.
  bench["can.max_stale_ticks"] = "50"
  bench["imu.stale_ms"] = "100"
  # ... and the deadline check: under TCG nearly every tick is late, which on the robot would be a fault.
  bench["realtime.max_missed_deadlines"] = "1000000"
  bench["realtime.max_consecutive_overruns"] = "1000000"
  bench["controller.config"] = "/bench/data/pat.cfg"   # the controller's tuning, copied next to this file
  bench["gamepad.device"] = "name:rmpwbc virtual pad"  # the bench's pad: uinput_gamepad (steps/60-gamepad.sh)
  section = ""
}
/^[[:space:]]*\[[^]]+\][[:space:]]*(#.*)?$/ {
  section = $0
  sub(/^[[:space:]]*\[/, "", section)
  sub(/\].*$/, "", section)
  print
  next
}
/^[[:space:]]*[A-Za-z0-9_.]+[[:space:]]*=/ {
  key = $0
  sub(/^[[:space:]]*/, "", key)
  sub(/[[:space:]]*=.*$/, "", key)
  full = section == "" ? key : section "." key
  if (full in bench) {
    print key " = " bench[full] "  # kernel bench (scripts/kernel-test/bench-robot-config.awk)"
    next
  }
}
{ print }
