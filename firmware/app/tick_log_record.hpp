// What the control thread hands to the non-real-time side every tick (through a lock-free ring): enough for the
// log line, the operator's status and the timing statistics, as one plain value. Nothing here is computed for
// the log's sake on the tick beyond copying.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/robot_lifecycle.hpp"
#include "firmware/app/teleop_event_log.hpp"
#include "hal/motor/safe_off_recovery.hpp"

namespace rmpwbc::app {

inline constexpr int kLogJoints = 6;

struct TickLogRecord {
  std::uint64_t tick = 0;
  std::int64_t time_ns = 0;                 // the tick's scheduled time (robot clock; virtual in lockstep)
  LifecycleState state = LifecycleState::kOff;
  bool fault_latched = false;
  std::array<char, RobotLifecycle::kReasonSize> reason{};
  std::uint32_t transitions = 0;
  std::array<LifecycleTransition, kLifecycleHistory> history{};

  // Timing of this tick (ns); wake latency is 0 in lockstep.
  std::int64_t wake_latency_ns = 0;
  std::int64_t read_ns = 0;
  std::int64_t control_ns = 0;
  std::int64_t write_ns = 0;
  std::int64_t total_ns = 0;
  bool overrun = false;
  std::uint32_t missed_deadlines = 0;
  std::uint64_t control_thread_allocations = 0;  // since the loop started (must stay 0)

  // Sensors.
  std::array<double, kLogJoints> q{}, qd{}, tau{};
  std::array<std::uint32_t, kLogJoints> joint_fault{};
  std::uint32_t fault_flags = 0;
  std::array<double, 4> imu_quaternion{};      // w, x, y, z
  std::array<double, 3> imu_gyro{}, imu_accel{};
  bool imu_fresh = false;
  std::array<double, 3> mocap_position{}, mocap_velocity{};
  bool mocap_fresh = false;

  // Commands sent.
  std::array<double, kLogJoints> q_des{}, qd_des{}, kp{}, kd{}, tau_ff{};

  // Controller (STEP only; zero otherwise).
  std::uint8_t gait_phase = 0;
  std::uint8_t safety_state = 0;
  std::uint8_t safety_reason = 0;
  std::array<double, 3> estimated_base_position{}, estimated_base_velocity{};
  double min_collision_distance = 0.0;
  std::uint64_t mpc_sequence = 0;
  std::uint64_t mpc_late_results = 0;
  std::array<double, 9> estimated_base_rotation{};  // body to world, row-major
  std::array<bool, 2> in_contact{};
  std::array<std::array<double, 3>, 2> mpc_force{}, wbc_force{}, footstep_target{};  // N, N, m (world)
  bool footstep_planned = false, footstep_clamped = false;
  std::uint8_t mpc_status = 0;
  std::int32_t active_collision_rmps = 0;
  std::int32_t qp_iterations = 0;

  // Bus and sensor diagnostics (cumulative).
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t replies_received = 0;
  std::uint64_t stale_joint_reads = 0;
  std::uint64_t clamped_commands = 0;
  std::uint64_t transport_errors = 0;
  std::uint64_t unknown_id_frames = 0;
  std::uint64_t malformed_frames = 0;
  std::array<std::uint32_t, kLogJoints> consecutive_stale{};
  std::array<std::uint64_t, kLogJoints> stale_reads_per_motor{};  // ticks without a reply (timeouts)
  std::array<std::uint64_t, kLogJoints> clamped_per_motor{};      // commands with a field clamped
  std::array<std::uint64_t, kLogJoints> velocity_saturated_per_motor{};  // replies with the velocity at full scale
  // The retried off sequence after a bus fault (hal/motor/safe_off_recovery.hpp).
  hal::motor::SafeOffPhase safe_off_phase = hal::motor::SafeOffPhase::kIdle;
  std::uint32_t safe_off_attempts = 0;
  std::uint8_t safe_off_confirmed = 0;   // motors that answered the exit
  std::uint64_t imu_packets = 0, imu_rejected = 0;
  std::uint64_t mocap_accepted = 0, mocap_rejected = 0, mocap_lost = 0;

  // The walking command (velocity_command_source.hpp): who commands, the request handed to the controller (body
  // frame: m/s, m/s, rad/s; valid_until on the controller's clock, s, +inf: until replaced) and what the shaper makes
  // of it this tick (firmware/control/velocity_command.hpp). Zero outside STEP.
  std::uint8_t command_source = 0;                 // CommandSource
  std::array<double, 3> command_request{};         // vx, vy, wz
  double command_valid_until = 0.0;
  std::array<double, 3> command_shaped{};          // vx, vy, wz followed this tick
  std::uint8_t command_clamped_axes = 0, command_deadband_axes = 0;  // control::kAxis* bits
  bool command_stale = false, command_ramping = false;
  std::uint64_t velocity_requests = 0;             // requests handed to the controller since start-up
  // The gamepad as the control thread sees it (gamepad_teleop.hpp).
  std::uint8_t pad_state = 0;                      // TeleopState
  bool pad_deadman = false;                        // held (in the reader's latest snapshot)
  std::array<double, 3> pad_request{};             // the pad's mapped vx, vy, wz while it commands
  std::uint64_t pad_frames = 0, pad_faults = 0, pad_disconnects = 0;
  std::int64_t pad_report_age_ns = 0;    // wall time since the reader's latest snapshot
  std::int64_t pad_event_age_ticks = 0;   // ticks since the pad's last event
  // The walking command's and the pad's events (teleop_event_log.hpp).
  std::uint32_t teleop_events = 0;
  std::array<TeleopEvent, kTeleopEventHistory> teleop_history{};
};

}  // namespace rmpwbc::app
