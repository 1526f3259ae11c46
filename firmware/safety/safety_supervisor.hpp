// The last stage before the motors: checks the robot's state and the controller's output every tick and, on a
// fault, takes the robot to a safe state - joint damping first (so a falling robot is caught softly rather than
// dropped), then motors off - and records why.
//
// Why latched: after a fault the controller's internal state (gait phase, MPC warm start, estimator) no longer
// describes the robot, so only an explicit reset() by the operator returns to kRunning.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::safety {

enum class SafetyState : std::uint8_t { kRunning, kDamping, kOff };

// The first fault that tripped the supervisor.
enum class FaultReason : std::uint8_t {
  kNone,
  kBaseTooLow,            // base height below the limit (a fall)
  kTiltTooLarge,          // roll or pitch beyond the limit
  kStanceFootLifted,      // a foot that should be in contact is higher than the limit
  kSensorFault,           // IMU or joints stale or invalid for longer than tolerated
  kControllerFault,       // the controller reported a failure for longer than tolerated
  kNonFiniteCommand,      // NaN or Inf in the command frame
  kJointVelocityLimit,    // a joint moves faster than its limit
  kExternalStop,          // the operator asked for a stop
  kEstimatorDivergence,   // the state estimate is non-finite or its base speed is beyond any real motion
  kJointPositionLimit,    // a joint is outside its URDF range (plus a margin)
  kTorqueSaturation,      // a motor has been at its torque limit for longer than tolerated
};

const char* toString(FaultReason reason);
const char* toString(SafetyState state);

struct SafetyLimits {
  double min_base_height = 0.25;        // m (data sheet's emergency stop)
  double max_tilt = 0.85;               // rad, roll or pitch (data sheet)
  double max_stance_foot_height = 0.1;  // m (data sheet)
  int max_sensor_fault_ticks = 5;       // consecutive faulty ticks tolerated (10 ms at 500 Hz)
  int max_controller_fault_ticks = 5;   // consecutive controller failures tolerated
  double damping_kd = 1.0;              // N m s/rad at every joint while damping
  double damping_duration = 2.0;        // s of damping before the motors are switched off
  double max_base_speed = 3.0;          // m/s, estimated; Pat's fastest push recovery stays below 1.5 m/s
  double joint_position_margin = 0.05;  // rad beyond the URDF limits before it is a fault (sensor noise, overshoot)
  double saturation_fraction = 0.98;    // of the effort limit counts as saturated
  int max_saturation_ticks = 100;       // consecutive saturated ticks tolerated (0.2 s: longer than a touchdown)
};

// What the supervisor looks at besides the raw frames: the estimator's and the gait's view of the robot.
template <int kFeet>
struct SafetyInputs {
  double base_height = 0.0;                 // m, estimated
  double roll = 0.0;                        // rad
  double pitch = 0.0;                       // rad
  std::array<bool, kFeet> foot_should_be_in_contact{};
  std::array<double, kFeet> foot_height{};  // m, estimated, world z
  bool controller_ok = true;                // the controller's own status this tick
  bool stop_requested = false;
  bool estimate_finite = true;              // every number of the state estimate is finite
  double base_speed = 0.0;                  // m/s, |estimated base linear velocity|
};

struct SafetyStatus {
  SafetyState state = SafetyState::kRunning;
  FaultReason reason = FaultReason::kNone;
  std::int64_t fault_time_ns = 0;
  int sensor_fault_ticks = 0;
  int controller_fault_ticks = 0;
  int saturation_ticks = 0;
  std::uint32_t sensor_flags = 0;  // the fault bits of the tick that tripped (or of the last tick while running)
};

template <int kJoints, int kFeet>
class SafetySupervisor {
 public:
  void setLimits(const SafetyLimits& limits) { limits_ = limits; }
  void setJointVelocityLimits(const std::array<double, kJoints>& limits) { velocity_limits_ = limits; }
  void setJointPositionLimits(const std::array<double, kJoints>& lower, const std::array<double, kJoints>& upper) {
    position_lower_ = lower;
    position_upper_ = upper;
  }
  void setJointEffortLimits(const std::array<double, kJoints>& limits) { effort_limits_ = limits; }
  [[nodiscard]] const SafetyLimits& limits() const { return limits_; }
  void reset() { status_ = SafetyStatus{}; }
  [[nodiscard]] const SafetyStatus& status() const { return status_; }

  // Checks this tick and, unless running, overwrites `command` with the safe-state command. Returns the state.
  SafetyState update(const io::SensorFrame<kJoints>& sensors, const SafetyInputs<kFeet>& inputs,
                     io::CommandFrame<kJoints>& command) {
    if (status_.state == SafetyState::kRunning) {
      status_.sensor_flags = sensors.fault_flags;
      const FaultReason reason = check(sensors, inputs, command);
      if (reason != FaultReason::kNone) {
        status_.state = SafetyState::kDamping;
        status_.reason = reason;
        status_.fault_time_ns = sensors.timestamp_ns;
      }
    }
    if (status_.state == SafetyState::kDamping) {
      const double elapsed = 1e-9 * static_cast<double>(sensors.timestamp_ns - status_.fault_time_ns);
      if (elapsed >= limits_.damping_duration) status_.state = SafetyState::kOff;
    }
    if (status_.state != SafetyState::kRunning) writeSafeCommand(command);
    return status_.state;
  }

 private:
  FaultReason check(const io::SensorFrame<kJoints>& sensors, const SafetyInputs<kFeet>& inputs,
                    const io::CommandFrame<kJoints>& command) {
    if (inputs.stop_requested) return FaultReason::kExternalStop;
    constexpr std::uint32_t kSensorFaults = io::kFaultJointStale | io::kFaultJointReported | io::kFaultImuStale |
                                            io::kFaultImuInvalid | io::kFaultBusError | io::kFaultImuFrozen |
                                            io::kFaultJointInvalid | io::kFaultJointVelocityImplausible;
    status_.sensor_fault_ticks = (sensors.fault_flags & kSensorFaults) != 0 ? status_.sensor_fault_ticks + 1 : 0;
    if (status_.sensor_fault_ticks > limits_.max_sensor_fault_ticks) return FaultReason::kSensorFault;
    status_.controller_fault_ticks = inputs.controller_ok ? 0 : status_.controller_fault_ticks + 1;
    if (status_.controller_fault_ticks > limits_.max_controller_fault_ticks) return FaultReason::kControllerFault;
    // A velocity reading at the MIT reply's full-scale code (the driver's kFaultJointVelocitySaturated: the joint
    // is at least that fast) is not a stop by itself: in the simulator's recoverable 30 N pushes a swing knee
    // reaches its motor's reportable speed (16.5 rad/s) for more than 10 ms, and stopping there made Pat fall.
    // One that the joint's position does not follow is a sensor fault (sensor_monitor.hpp, above); a joint that
    // does run away is stopped by its position limit (below).
    // NaN compares false everywhere, so each limit is written to fail on NaN as well.
    if (!inputs.estimate_finite || !(inputs.base_speed <= limits_.max_base_speed)) {
      return FaultReason::kEstimatorDivergence;
    }
    if (!(inputs.base_height >= limits_.min_base_height)) return FaultReason::kBaseTooLow;
    if (!(std::abs(inputs.roll) <= limits_.max_tilt) || !(std::abs(inputs.pitch) <= limits_.max_tilt)) {
      return FaultReason::kTiltTooLarge;
    }
    for (int f = 0; f < kFeet; ++f) {
      if (inputs.foot_should_be_in_contact[f] && !(inputs.foot_height[f] <= limits_.max_stance_foot_height)) {
        return FaultReason::kStanceFootLifted;
      }
    }
    bool saturated = false;
    for (int j = 0; j < kJoints; ++j) {
      const double qj = sensors.joint_position[j];
      if (!(qj >= position_lower_[j] - limits_.joint_position_margin) ||
          !(qj <= position_upper_[j] + limits_.joint_position_margin)) {
        return FaultReason::kJointPositionLimit;
      }
      saturated = saturated || std::abs(sensors.joint_torque[j]) >= limits_.saturation_fraction * effort_limits_[j];
    }
    status_.saturation_ticks = saturated ? status_.saturation_ticks + 1 : 0;
    if (status_.saturation_ticks > limits_.max_saturation_ticks) return FaultReason::kTorqueSaturation;
    for (int j = 0; j < kJoints; ++j) {
      if (!(std::abs(sensors.joint_velocity[j]) <= velocity_limits_[j])) return FaultReason::kJointVelocityLimit;
      const io::JointCommand& c = command.joints[j];
      if (!std::isfinite(c.q_des) || !std::isfinite(c.qd_des) || !std::isfinite(c.kp) || !std::isfinite(c.kd) ||
          !std::isfinite(c.tau_ff)) {
        return FaultReason::kNonFiniteCommand;
      }
    }
    return FaultReason::kNone;
  }

  void writeSafeCommand(io::CommandFrame<kJoints>& command) const {
    const bool on = status_.state == SafetyState::kDamping;
    for (io::JointCommand& c : command.joints) {
      c = io::JointCommand{};
      c.kd = on ? limits_.damping_kd : 0.0;
      c.enable = on;
    }
  }

  SafetyLimits limits_{};
  std::array<double, kJoints> velocity_limits_ = filled(1e9);
  std::array<double, kJoints> position_lower_ = filled(-1e9);
  std::array<double, kJoints> position_upper_ = filled(1e9);
  std::array<double, kJoints> effort_limits_ = filled(1e9);
  SafetyStatus status_{};

  static std::array<double, kJoints> filled(double value) {
    std::array<double, kJoints> a{};
    a.fill(value);
    return a;
  }
};

inline const char* toString(FaultReason reason) {
  switch (reason) {
    case FaultReason::kNone: return "none";
    case FaultReason::kBaseTooLow: return "base too low";
    case FaultReason::kTiltTooLarge: return "roll or pitch too large";
    case FaultReason::kStanceFootLifted: return "stance foot lifted";
    case FaultReason::kSensorFault: return "sensor fault";
    case FaultReason::kControllerFault: return "controller fault";
    case FaultReason::kNonFiniteCommand: return "non-finite command";
    case FaultReason::kJointVelocityLimit: return "joint velocity limit";
    case FaultReason::kExternalStop: return "external stop";
    case FaultReason::kEstimatorDivergence: return "estimator divergence";
    case FaultReason::kJointPositionLimit: return "joint position limit";
    case FaultReason::kTorqueSaturation: return "sustained torque saturation";
  }
  return "unknown";
}

inline const char* toString(SafetyState state) {
  switch (state) {
    case SafetyState::kRunning: return "running";
    case SafetyState::kDamping: return "damping";
    case SafetyState::kOff: return "off";
  }
  return "unknown";
}

}  // namespace rmpwbc::safety
