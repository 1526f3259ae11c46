// What the controller sends each tick: per joint, the motor controller's PD plus feed-forward law
//   tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff
// expressed on the joint side. The HAL converts to each motor's output side (belt ratio, sign) and packs it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace rmpwbc::io {

struct JointCommand {
  double q_des = 0.0;    // rad
  double qd_des = 0.0;   // rad/s
  double kp = 0.0;       // N m/rad
  double kd = 0.0;       // N m s/rad
  double tau_ff = 0.0;   // N m
  bool enable = false;   // false: the motor is sent a zero-torque command (and motor mode is left on shutdown)
};

template <int kJoints>
struct CommandFrame {
  std::int64_t timestamp_ns = 0;
  std::array<JointCommand, kJoints> joints{};
};

}  // namespace rmpwbc::io
