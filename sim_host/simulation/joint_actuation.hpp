// What sits between the controller's frames and the ODE joints: the simulator's side of the hardware interface.
//
// The lockstep loop (simulation.hpp) calls, per control tick:
//   read(frame)        the controller's sensor frame: joint part (the IMU and mocap parts are the loop's)
//   write(commands)    the controller's command frame
//   beginInterval()    once, before the physics steps of the tick
//   jointTorques(...)  every physics step: the torque to apply during the step, from the joints' state
//   endInterval(q, qd) once, after the last physics step of the tick, with the joints' state at its end
// Two implementations: DirectTorqueActuation (below: the MIT-mode law evaluated in the simulator, quantized
// encoders, no CAN; for tests and as a reference) and MitBusActuation (mit_bus_actuation.hpp: the HAL MotorBus
// driver, the in-process CAN bus and the emulated motor controllers, i.e. the robot's own driver code).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "sim_host/sensors/joint_encoders.hpp"

namespace rmpwbc::sim {

// Zero is success (the loop runner's convention).
enum class ActuationStatus : std::uint8_t { kOk = 0, kDegraded, kFault };

template <int kJoints>
class JointActuation {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;

  JointActuation() = default;
  JointActuation(const JointActuation&) = delete;
  JointActuation& operator=(const JointActuation&) = delete;
  virtual ~JointActuation() = default;

  // Start of a run, with the joints' initial state (start-up; may talk to the emulated motors).
  virtual void reset(const JointVector& q, const JointVector& qd) = 0;
  // Fills the joint part of the sensor frame. q_true/qd_true: the joints now (used by emulators without a bus).
  virtual ActuationStatus read(io::SensorFrame<kJoints>& frame, const JointVector& q_true,
                               const JointVector& qd_true) = 0;
  virtual ActuationStatus write(const io::CommandFrame<kJoints>& commands) = 0;
  virtual void beginInterval() {}
  virtual void jointTorques(const JointVector& q, const JointVector& qd, double dt, JointVector& tau) = 0;
  virtual void endInterval(const JointVector& /*q*/, const JointVector& /*qd*/) {}
  // True if the actuators model the joint friction themselves (the world then adds none).
  [[nodiscard]] virtual bool appliesJointFriction() const = 0;
  [[nodiscard]] virtual const char* name() const = 0;
};

// The joint-side MIT law tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, evaluated on every physics step as a
// motor controller would at its high rate, clamped to the joint's effort limit; a disabled joint gets zero.
// Joint positions and velocities are reported through quantized encoders; the reported torque is the last one
// applied.
template <int kJoints>
class DirectTorqueActuation final : public JointActuation<kJoints> {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;

  DirectTorqueActuation(const std::array<double, kJoints>& effort_limits,
                        const std::array<double, kJoints>& gear_ratios, const EncoderSettings& encoders,
                        std::uint64_t seed)
      : effort_limits_(effort_limits), encoders_(encoders, gear_ratios, seed) {}

  void reset(const JointVector& /*q*/, const JointVector& /*qd*/) override {
    commands_ = io::CommandFrame<kJoints>{};
    last_tau_.setZero();
    encoders_.reset();
  }

  ActuationStatus read(io::SensorFrame<kJoints>& frame, const JointVector& q_true,
                       const JointVector& qd_true) override {
    JointVector q;
    JointVector qd;
    encoders_.measure(q_true, qd_true, q, qd);
    frame.joint_position = q;
    frame.joint_velocity = qd;
    frame.joint_torque = last_tau_;
    frame.joint_fault.setZero();
    return ActuationStatus::kOk;
  }

  ActuationStatus write(const io::CommandFrame<kJoints>& commands) override {
    commands_ = commands;
    return ActuationStatus::kOk;
  }

  void jointTorques(const JointVector& q, const JointVector& qd, double /*dt*/, JointVector& tau) override {
    for (int j = 0; j < kJoints; ++j) {
      const io::JointCommand& c = commands_.joints[static_cast<std::size_t>(j)];
      double t = 0.0;
      if (c.enable) {
        t = c.kp * (c.q_des - q[j]) + c.kd * (c.qd_des - qd[j]) + c.tau_ff;
        const double limit = effort_limits_[static_cast<std::size_t>(j)];
        t = std::isfinite(t) ? std::clamp(t, -limit, limit) : 0.0;
      }
      tau[j] = t;
    }
    last_tau_ = tau;
  }

  [[nodiscard]] bool appliesJointFriction() const override { return false; }
  [[nodiscard]] const char* name() const override { return "direct"; }

 private:
  std::array<double, kJoints> effort_limits_;
  JointEncoders<kJoints> encoders_;
  io::CommandFrame<kJoints> commands_{};
  JointVector last_tau_ = JointVector::Zero();
};

}  // namespace rmpwbc::sim
