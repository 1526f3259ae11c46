// The simplest mechanical load for emulated motors running on their own, without the physics engine: each joint
// a rigid inertia about its axis, no gravity, no contact. Used by pat-motor-emulator, which puts Pat's motors on a
// real CAN interface, so the firmware can be run against motors whose joints move when torque is applied
// (a PD hold settles, a torque spins the joint) with nothing else in the loop.
//
// advance(motors, dt_total) steps the motors' torque model and the joints together at the physics step (the
// motors' control period by default), semi-implicit Euler: qd += tau / J * dt, then q += qd * dt (stable for
// the PD gains the MIT protocol allows with the inertias used here: see the test). Allocation-free.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "sim_host/motors/emulated_motor_set.hpp"

namespace rmpwbc::sim::motors {

template <int kJoints>
class RigidJointLoad {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;

  // inertia: joint-side rotational inertia of each joint (kg m^2, > 0); step: physics step (s, > 0).
  RigidJointLoad(const JointVector& inertia, double step) : inertia_(inertia), step_(step) {
    position_.setZero();
    velocity_.setZero();
    torque_.setZero();
  }

  // Advances by `duration` (s) in whole physics steps, carrying the remainder to the next call so that the
  // emulated time follows the wall clock without drift. At most max_steps steps per call: a caller that fell
  // far behind (a stalled process) skips the rest instead of catching up in a burst; skipped() counts them.
  void advance(EmulatedMotorSet<kJoints>& motors, double duration, std::int64_t max_steps = 4000) {
    pending_ += duration;
    std::int64_t steps = 0;
    while (pending_ >= step_ && steps < max_steps) {
      motors.step(position_, velocity_, step_, torque_);
      velocity_.array() += torque_.array() / inertia_.array() * step_;
      position_ += velocity_ * step_;
      pending_ -= step_;
      ++steps;
    }
    if (pending_ >= step_) {
      skipped_ += static_cast<std::int64_t>(std::floor(pending_ / step_));
      pending_ = std::fmod(pending_, step_);
    }
    steps_ += steps;
    motors.sense(position_, velocity_);
  }

  [[nodiscard]] const JointVector& position() const { return position_; }
  [[nodiscard]] const JointVector& velocity() const { return velocity_; }
  [[nodiscard]] const JointVector& torque() const { return torque_; }
  void setState(const JointVector& position, const JointVector& velocity) {
    position_ = position;
    velocity_ = velocity;
  }
  [[nodiscard]] std::int64_t steps() const { return steps_; }
  [[nodiscard]] std::int64_t skipped() const { return skipped_; }

 private:
  JointVector inertia_;
  double step_;
  double pending_ = 0.0;
  JointVector position_;
  JointVector velocity_;
  JointVector torque_;
  std::int64_t steps_ = 0;
  std::int64_t skipped_ = 0;
};

}  // namespace rmpwbc::sim::motors
