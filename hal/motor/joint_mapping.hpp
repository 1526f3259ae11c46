// Where each joint's motor sits on the bus and how joint-side values relate to the motor's output shaft.
//
//   q_motor   = direction * ratio * (q_joint - zero_offset)
//   qd_motor  = direction * ratio * qd_joint
//   tau_joint = direction * ratio * tau_motor
//   kp_motor  = kp_joint / ratio^2,   kd_motor = kd_joint / ratio^2
//
// `ratio` is the external reduction between the motor's output shaft and the joint (1 for a joint driven
// directly, 14/9 for Pat's knee belt): the motor turns `ratio` times as far as the joint, so the joint sees
// ratio times the torque. The gain rule follows from tau_joint = ratio * tau_motor and q_motor = ratio * q_joint:
// a joint stiffness kp_joint needs kp_motor = kp_joint / ratio^2 on the motor. `direction` (+1/-1) absorbs a
// motor mounted against the joint's positive axis; `zero_offset` is the joint angle at which the motor reads 0.
#pragma once

#include <array>
#include <cstdint>

#include "hal/motor/motor_spec.hpp"

namespace rmpwbc::hal::motor {

struct JointMotorMap {
  const char* joint_name = "";
  std::uint16_t motor_id = 0;      // CAN id (1..255)
  MotorType type = MotorType::kAk80_9;
  int direction = 1;               // +1 or -1
  double ratio = 1.0;              // external (belt) reduction, motor output turns per joint turn
  double zero_offset = 0.0;        // rad, joint angle where the motor reports zero
};

// Joint-side <-> motor-side conversions (pure, inline: they are on the tick path of driver and emulator).
inline double motorPositionFromJoint(const JointMotorMap& m, double q) {
  return m.direction * m.ratio * (q - m.zero_offset);
}
inline double jointPositionFromMotor(const JointMotorMap& m, double q_motor) {
  return m.direction * q_motor / m.ratio + m.zero_offset;
}
inline double motorVelocityFromJoint(const JointMotorMap& m, double qd) { return m.direction * m.ratio * qd; }
inline double jointVelocityFromMotor(const JointMotorMap& m, double qd_motor) {
  return m.direction * qd_motor / m.ratio;
}
inline double motorTorqueFromJoint(const JointMotorMap& m, double tau) { return m.direction * tau / m.ratio; }
inline double jointTorqueFromMotor(const JointMotorMap& m, double tau_motor) {
  return m.direction * m.ratio * tau_motor;
}
inline double motorGainFromJoint(const JointMotorMap& m, double gain) { return gain / (m.ratio * m.ratio); }

// Pat's knee belt: 14/9 (paper; the joint's total reduction is then 9 * 14/9 = 14).
inline constexpr double kPatKneeBeltRatio = 14.0 / 9.0;
inline constexpr int kPatJointCount = 6;

// Pat's six joints in the controller's order: left abduction, hip, knee, then right abduction, hip, knee.
// Motor ids 1..6 in the same order; abduction AK60-6, hip and knee AK80-9, knee through the belt.
// The direction signs are our choice, to be confirmed on the robot (see hal/README.md): the right leg's motors
// are the left ones turned 180 degrees about the vertical, which flips the sense of all three.
std::array<JointMotorMap, kPatJointCount> patJointMapping();

enum class MappingError : std::uint8_t {
  kNone = 0,
  kBadMotorId,       // 0 or above 255
  kDuplicateId,
  kBadDirection,     // not +1 or -1
  kBadRatio,         // not finite or not positive
  kBadOffset,        // not finite
  kBadMotorType,
};
const char* toString(MappingError error);

// Checks one mapping table; on failure `bad_joint` names the first offending joint index.
template <std::size_t kJoints>
MappingError validateMapping(const std::array<JointMotorMap, kJoints>& mapping, int& bad_joint);

}  // namespace rmpwbc::hal::motor

#include "hal/motor/joint_mapping_impl.hpp"
