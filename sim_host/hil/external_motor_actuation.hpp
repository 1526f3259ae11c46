// The actuation of a simulated robot whose controller is another process (hardware in the loop): the emulated
// MIT-mode motor controllers sit on the device end of a CAN transport that the robot program opened (a UNIX-domain
// SOCK_SEQPACKET socket or SocketCAN), exactly as the real motors sit on the robot's bus. The HIL server collects
// each tick's frames (collect(), up to the lockstep SYNC frame), advances the world, sends the IMU and mocap
// samples and then the replies (sendReplies()), so that the program's next read finds them all.
#pragma once

#include <chrono>
#include <memory>

#include "hal/can/can_transport.hpp"
#include "hal/can/lockstep_transport.hpp"
#include "hal/motor/motor_spec.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "sim_host/simulation/joint_actuation.hpp"

namespace rmpwbc::sim {

enum class CollectResult : std::uint8_t {
  kSync,      // the tick's commands are complete (lockstep)
  kIdle,      // no more frames within the timeout (real-time mode: the tick's frames so far were taken)
  kClosed,    // the robot program closed the bus (it went OFF or exited)
};

template <int kJoints>
class ExternalMotorActuation final : public JointActuation<kJoints> {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  using Mapping = std::array<hal::motor::JointMotorMap, static_cast<std::size_t>(kJoints)>;

  ExternalMotorActuation(hal::can::CanTransport& device_side, const Mapping& mapping,
                         const motors::EmulatedMotorSettings& settings = {})
      : transport_(device_side), mapping_(mapping), settings_(settings) {
    motors_ = std::make_unique<motors::EmulatedMotorSet<kJoints>>(transport_, mapping_, settings_);
  }

  // A fresh set of motor controllers at the joints' state, each with one reply queued (as after "enter motor
  // mode"): the state an in-process run starts from (MitBusActuation::reset), so that a hardware-in-the-loop run
  // released at this instant continues exactly as the in-process run does.
  void reset(const JointVector& q, const JointVector& qd) override {
    motors_ = std::make_unique<motors::EmulatedMotorSet<kJoints>>(transport_, mapping_, settings_);
    hal::can::CanFrame enter;
    for (int j = 0; j < kJoints; ++j) {
      hal::motor::packSpecial(mapping_[static_cast<std::size_t>(j)].motor_id,
                              hal::motor::SpecialCommand::kEnterMotorMode, enter);
      motors_->dispatch(enter);
    }
    JointVector tau;
    motors_->step(q, qd, 0.0, tau);
    motors_->sense(q, qd);
  }

  // Not used: the robot program reads and writes the bus itself.
  ActuationStatus read(io::SensorFrame<kJoints>&, const JointVector&, const JointVector&) override {
    return ActuationStatus::kOk;
  }
  ActuationStatus write(const io::CommandFrame<kJoints>&) override { return ActuationStatus::kOk; }
  void jointTorques(const JointVector& q, const JointVector& qd, double dt, JointVector& tau) override {
    motors_->step(q, qd, dt, tau);
  }
  void endInterval(const JointVector& q, const JointVector& qd) override { motors_->sense(q, qd); }
  [[nodiscard]] bool appliesJointFriction() const override { return true; }
  [[nodiscard]] const char* name() const override { return "external"; }

  // Takes frames until the SYNC frame (lockstep) or until none arrives within `timeout`.
  CollectResult collect(std::chrono::microseconds timeout, bool until_sync) {
    hal::can::CanFrame frame;
    for (;;) {
      const hal::can::CanStatus status = transport_.receive(frame, timeout);
      if (status == hal::can::CanStatus::kTimeout) return CollectResult::kIdle;
      if (status == hal::can::CanStatus::kBusError) return CollectResult::kClosed;
      if (status != hal::can::CanStatus::kOk) continue;
      if (hal::can::isLockstepSync(frame)) {
        ++syncs_;
        if (until_sync) return CollectResult::kSync;
        continue;
      }
      ++frames_;
      motors_->dispatch(frame);
    }
  }

  // The replies; in lockstep followed by the SYNC that closes this period's answer.
  void sendReplies(bool lockstep) {
    motors_->sendReplies();
    if (lockstep) {
      hal::can::CanFrame sync;
      sync.id = hal::can::kLockstepSyncId;
      sync.dlc = 0;
      transport_.send(sync);
    }
  }
  motors::EmulatedMotorSet<kJoints>& motors() { return *motors_; }
  [[nodiscard]] std::uint64_t framesTaken() const { return frames_; }
  [[nodiscard]] std::uint64_t syncs() const { return syncs_; }

 private:
  hal::can::CanTransport& transport_;
  Mapping mapping_;
  motors::EmulatedMotorSettings settings_;
  std::unique_ptr<motors::EmulatedMotorSet<kJoints>> motors_;
  std::uint64_t frames_ = 0;
  std::uint64_t syncs_ = 0;
};

}  // namespace rmpwbc::sim
