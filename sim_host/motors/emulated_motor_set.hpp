// All emulated motors of a robot on one in-process bus (device side), stepped by the simulator.
//
// Lockstep use per control tick (the robot's timing): the driver writes, then
//   motors.processCommands();           // take every queued frame, by id
//   for each physics step: tau = motors.step(q, qd, dt)
//   motors.sense(q, qd);                // the joints' state after the last step
//   motors.sendReplies();               // one reply per frame taken, from that state
// and the driver's next read() gets the replies. service() = processCommands() + sendReplies() for callers
// that want the real motors' reply-at-once timing (replies then carry the state from before the physics step).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "hal/can/can_transport.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "sim_host/motors/emulated_motor.hpp"

namespace rmpwbc::sim::motors {

template <int kJoints>
class EmulatedMotorSet {
 public:
  using Mapping = std::array<hal::motor::JointMotorMap, static_cast<std::size_t>(kJoints)>;
  using JointVector = Eigen::Matrix<double, kJoints, 1>;

  EmulatedMotorSet(hal::can::CanTransport& device_side, const Mapping& mapping,
                   const EmulatedMotorSettings& settings = {})
      : transport_(device_side) {
    for (std::size_t j = 0; j < motors_.size(); ++j) motors_[j] = EmulatedMotor(mapping[j], settings);
  }

  // Takes every frame queued for the motors (bounded), dispatching by CAN id. Frames for ids not on this bus
  // are dropped and counted.
  void processCommands() {
    hal::can::CanFrame frame;
    for (int n = 0; n < kMaxFramesPerCall; ++n) {
      if (transport_.receive(frame, std::chrono::microseconds{0}) != hal::can::CanStatus::kOk) break;
      dispatch(frame);
    }
  }

  // Hands one frame to the motor it is addressed to; false (and counted) when no motor has its id.
  bool dispatch(const hal::can::CanFrame& frame) {
    for (auto& motor : motors_) {
      if (motor.mapping().motor_id == frame.id) {
        motor.handleFrame(frame);
        return true;
      }
    }
    ++unknown_frames_;
    return false;
  }

  void sendReplies() {
    hal::can::CanFrame frame;
    for (auto& motor : motors_) {
      while (motor.popReply(frame)) {
        if (transport_.send(frame) != hal::can::CanStatus::kOk) {
          ++lost_replies_;
        }
      }
    }
  }

  void service() {
    processCommands();
    sendReplies();
  }

  // Joint torques for one physics step of length dt, given the joints' positions and velocities.
  void step(const JointVector& q, const JointVector& qd, double dt, JointVector& tau) {
    for (std::size_t j = 0; j < motors_.size(); ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      tau[row] = motors_[j].step(q[row], qd[row], dt);
    }
  }

  // The joints' state at the end of an interval, for the replies that follow (see EmulatedMotor::sense).
  void sense(const JointVector& q, const JointVector& qd) {
    for (std::size_t j = 0; j < motors_.size(); ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      motors_[j].sense(q[row], qd[row]);
    }
  }

  // One joint's torque for a physics step (for simulators that walk their joints one by one).
  double stepJoint(int joint, double q, double qd, double dt) {
    return motors_[static_cast<std::size_t>(joint)].step(q, qd, dt);
  }

  EmulatedMotor& motor(int joint) { return motors_[static_cast<std::size_t>(joint)]; }
  const EmulatedMotor& motor(int joint) const { return motors_[static_cast<std::size_t>(joint)]; }
  [[nodiscard]] std::uint64_t unknownFrames() const { return unknown_frames_; }
  [[nodiscard]] std::uint64_t lostReplies() const { return lost_replies_; }

 private:
  static constexpr int kMaxFramesPerCall = 16 * kJoints;

  hal::can::CanTransport& transport_;
  std::array<EmulatedMotor, static_cast<std::size_t>(kJoints)> motors_{};
  std::uint64_t unknown_frames_ = 0;
  std::uint64_t lost_replies_ = 0;
};

}  // namespace rmpwbc::sim::motors
