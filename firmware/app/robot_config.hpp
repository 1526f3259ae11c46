// The robot configuration of pat-firmware: everything about the robot computer and its wiring (as opposed to
// the controller's tuning in pat.cfg, which the robot configuration names). Read once at start-up, strictly: every
// key must be present, no key may be unknown or repeated, and every value must lie in its range; the first
// problem refuses start with `file:line: key: problem` (or `file: missing key ...`).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/app/gamepad_config.hpp"
#include "firmware/control/velocity_command.hpp"
#include "firmware/app/firmware_messages.hpp"
#include "hal/motor/joint_mapping.hpp"

namespace rmpwbc::app {

inline constexpr int kRobotJoints = hal::motor::kPatJointCount;

enum class CanKind : std::uint8_t { kSocketCan, kUnix };
enum class LoopMode : std::uint8_t {
  kRealtime,  // absolute clock_nanosleep every period (the robot)
  kLockstep,  // a tick as soon as the previous one's replies and sensor samples are in (a lockstep simulator)
};

struct RobotConfig {
  std::string origin;                      // the file it was read from

  // [can]
  CanKind can_kind = CanKind::kSocketCan;
  std::string can_target;                  // interface name (socketcan) or socket path (unix)
  int reply_timeout_us = 200;              // per missing reply in a tick
  int connect_timeout_ms = 200;            // CONNECT: how long each motor may take to answer
  int max_stale_ticks = 5;                 // consecutive ticks without a reply before DAMPING
  // After a bus fault: the period of the retried off sequence (zero torque, exit motor mode) until every motor
  // has answered it (hal/motor/safe_off_recovery.hpp).
  int safe_off_retry_ms = 100;

  // [motors]: one id, direction and zero offset per joint, in the controller's joint order
  std::array<hal::motor::JointMotorMap, kRobotJoints> joints = hal::motor::patJointMapping();

  // [imu]
  std::string imu_device;                  // serial device (or the simulator's pseudo-terminal)
  int imu_baud = 921600;
  int imu_stale_ms = 10;

  // [mocap]
  std::string mocap_address = "127.0.0.1";
  int mocap_port = 0;
  int mocap_body_id = 0;
  int mocap_stale_ms = 50;
  bool mocap_required = true;              // STEP needs it (the TVR planner's velocity)

  // [realtime]
  int control_priority = 80;               // SCHED_FIFO
  int control_cpu = -1;                    // -1: not pinned
  int mpc_priority = 60;                   // the MPC thread: below the control thread
  int mpc_cpu = -1;
  bool realtime_required = false;          // refuse to start without SCHED_FIFO and locked memory
  bool mpc_thread = true;                  // false: the MPC solves inside the control tick (for comparison only)
  // The deadline check (overrun_guard.hpp): a gap of more than this many skipped periods, or more late ticks in a
  // row than this, damps the robot.
  int max_missed_deadlines = 5;
  int max_consecutive_overruns = 5;

  // [loop]
  LoopMode loop_mode = LoopMode::kRealtime;
  int period_us = 2000;                    // 500 Hz
  int lockstep_timeout_ms = 2000;          // lockstep: how long a tick may wait for the simulator

  // [hold]: ramp to the stepping posture while the robot is held
  double hold_duration = 2.0;              // s
  double hold_kp = 20.0;                   // N m/rad, joint side
  double hold_kd = 0.5;                    // N m s/rad
  std::array<double, kRobotJoints> hold_posture{};  // rad, joint order

  // [step]
  double step_start_delay = 0.1;           // s after STEP starts until the step-in-place command


  // [gamepad]: the operator's pad and its mapping (gamepad_config.hpp)
  GamepadConfig gamepad{};

  // [stop]: operator stop and shutdown: joint damping, then exit motor mode
  double damping_kd = 1.0;                 // N m s/rad
  double damping_duration = 1.0;           // s

  // [log]
  std::string log_path;                    // ending in .mcap: MCAP; "none": no log; else one CSV line per tick
  int log_every_ticks = 1;
  // MCAP only: a chunk closes at this many bytes of uncompressed records or this much robot time, whichever comes
  // first (a power loss or a full disk loses at most the open chunk), and is compressed with log_compression.
  int log_chunk_bytes = 1 << 20;
  double log_chunk_seconds = 0.5;
  std::string log_compression = "zstd";    // none | zstd

  // [live]: the live view, a Foxglove WebSocket server (firmware/telemetry/) on the non-real-time side, fed the
  // same records as the log; loopback only unless the address says otherwise (README: an SSH tunnel).
  bool live_enabled = false;
  std::string live_address = "127.0.0.1";
  int live_port = 8765;                    // 0: the kernel picks a free port (printed at start)
  int live_max_clients = 4;
  std::array<double, kFirmwareChannels> live_rate_hz{};  // per channel (firmwareChannels() order), Hz of robot time; 0: not served

  // [operator]
  std::string operator_socket;             // UNIX datagram socket pat-ctl talks to

  // [controller]
  std::string controller_config;           // pat.cfg; a relative path is relative to this file's folder
};

// Reads and validates the file; throws config::ConfigError naming the file, line, key and allowed range.
RobotConfig loadRobotConfig(const std::string& path);
RobotConfig parseRobotConfig(const std::string& text, const std::string& origin);

}  // namespace rmpwbc::app
