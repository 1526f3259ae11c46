// What the controller receives each tick. Filled by the HAL on the robot and by the simulator on the host;
// the controller cannot tell them apart.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace rmpwbc::io {

// Bits of SensorFrame::fault_flags and of the per-joint flags. A set bit means the value it guards is not to be
// trusted this tick; the safety supervisor decides what follows.
enum SensorFault : std::uint32_t {
  kFaultNone = 0,
  kFaultJointStale = 1u << 0,      // a motor did not answer this tick (value is the last one received)
  kFaultJointReported = 1u << 1,   // a motor reported an error code
  kFaultImuStale = 1u << 2,
  kFaultImuInvalid = 1u << 3,      // non-finite or non-unit orientation, out-of-range rates
  kFaultMocapStale = 1u << 4,
  kFaultMocapInvalid = 1u << 5,
  kFaultBusError = 1u << 6,        // the CAN transport reported an error
  kFaultImuFrozen = 1u << 7,       // the IMU repeats an identical sample (a hung sensor or driver)
  kFaultJointInvalid = 1u << 8,    // a joint position, velocity or torque is NaN or Inf
  kFaultJointVelocitySaturated = 1u << 9,  // the reply's velocity is at its full-scale code: true value unknown
  kFaultJointVelocityImplausible = 1u << 10,  // a full-scale velocity the joint's position does not follow
};

struct ImuSample {
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  // body to world
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      // body frame, rad/s
  Eigen::Vector3d linear_acceleration{Eigen::Vector3d::Zero()};   // body frame, specific force, m/s^2
  std::int64_t timestamp_ns = 0;                                  // when the sample was taken
  bool valid = false;
};

struct MocapSample {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};   // marker (base origin) in world, m
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};   // world frame, m/s
  std::int64_t timestamp_ns = 0;
  bool valid = false;
};

template <int kJoints>
struct SensorFrame {
  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  std::int64_t timestamp_ns = 0;                       // the tick's time on the controller's clock
  JointVector joint_position = JointVector::Zero();    // rad, joint side (belt scaling applied by the HAL)
  JointVector joint_velocity = JointVector::Zero();    // rad/s, joint side
  JointVector joint_torque = JointVector::Zero();      // N m, joint side, as the motor reports it
  Eigen::Matrix<std::uint32_t, kJoints, 1> joint_fault = Eigen::Matrix<std::uint32_t, kJoints, 1>::Zero();
  ImuSample imu;
  MocapSample mocap;
  std::uint32_t fault_flags = kFaultNone;              // union of all faults this tick
};

}  // namespace rmpwbc::io
