// The robot's own actuation path, in process: the controller's commands go through the HAL MotorBus driver
// (joint -> motor side, MIT-mode packing) onto the in-process CAN bus; the emulated motor controllers
// (sim_host/motors) take the frames, run their PD + feed-forward law with torque/speed/voltage limits and joint
// friction at the physics rate, and answer with quantized reply frames, which the driver's read() turns back into
// the sensor frame's joint part (with its stale/fault flags). Timing per control tick:
//   driver.write -> motors take the frames -> physics steps (motors compute torques from the joint state)
//   -> motors send replies (state at the end of the tick) -> next tick's driver.read.
#pragma once

#include "hal/can/in_process_bus.hpp"
#include "hal/motor/motor_bus.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "sim_host/simulation/joint_actuation.hpp"

namespace rmpwbc::sim {

template <int kJoints>
class MitBusActuation final : public JointActuation<kJoints> {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  using Mapping = std::array<hal::motor::JointMotorMap, static_cast<std::size_t>(kJoints)>;

  explicit MitBusActuation(const Mapping& mapping, const hal::motor::MotorBusSettings& bus_settings = {},
                           const motors::EmulatedMotorSettings& motor_settings = {})
      : driver_(bus_.host(), mapping, bus_settings), motors_(bus_.device(), mapping, motor_settings) {}

  // Configures and activates the driver (enter motor mode + zero torque to every motor), lets the motors see
  // the joints' initial state, and queues their first replies.
  void reset(const JointVector& q, const JointVector& qd) override {
    bus_.clear();
    if (driver_.state() == hal::motor::MotorBusState::kActive) driver_.deactivate();
    if (driver_.state() == hal::motor::MotorBusState::kFault) driver_.recover();
    if (driver_.state() == hal::motor::MotorBusState::kUnconfigured) driver_.configure();
    driver_.activate();
    motors_.processCommands();
    JointVector tau;
    motors_.step(q, qd, 0.0, tau);
    motors_.sendReplies();
  }

  ActuationStatus read(io::SensorFrame<kJoints>& frame, const JointVector& /*q_true*/,
                       const JointVector& /*qd_true*/) override {
    return toStatus(driver_.read(frame));
  }
  ActuationStatus write(const io::CommandFrame<kJoints>& commands) override {
    return toStatus(driver_.write(commands));
  }
  void beginInterval() override { motors_.processCommands(); }
  void jointTorques(const JointVector& q, const JointVector& qd, double dt, JointVector& tau) override {
    motors_.step(q, qd, dt, tau);
  }
  // The replies carry the joints' state at the end of the interval, the instant they are sent. (The motors'
  // last step() saw the state that physics step started from: one physics step older, which was enough to
  // destabilise the stand's high-gain balance loop.)
  void endInterval(const JointVector& q, const JointVector& qd) override {
    motors_.sense(q, qd);
    motors_.sendReplies();
  }
  [[nodiscard]] bool appliesJointFriction() const override { return true; }
  [[nodiscard]] const char* name() const override { return "mit-can"; }

  hal::can::InProcessBus& bus() { return bus_; }
  hal::motor::MotorBus<kJoints>& driver() { return driver_; }
  motors::EmulatedMotorSet<kJoints>& motors() { return motors_; }

 private:
  static ActuationStatus toStatus(hal::motor::MotorBusStatus s) {
    switch (s) {
      case hal::motor::MotorBusStatus::kOk: return ActuationStatus::kOk;
      case hal::motor::MotorBusStatus::kStale:
      case hal::motor::MotorBusStatus::kMotorFault:
      case hal::motor::MotorBusStatus::kBadCommand: return ActuationStatus::kDegraded;
      default: return ActuationStatus::kFault;
    }
  }

  hal::can::InProcessBus bus_;
  hal::motor::MotorBus<kJoints> driver_;
  motors::EmulatedMotorSet<kJoints> motors_;
};

}  // namespace rmpwbc::sim
