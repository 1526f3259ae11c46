// The actuation of a simulated robot whose controller is another process (hardware in the loop): the emulated
// MIT-mode motor controllers sit on the device end of a CAN transport that the robot program opened (a UNIX-domain
// SOCK_SEQPACKET socket or SocketCAN), exactly as the real motors sit on the robot's bus. The HIL server collects
// each tick's frames (collect(), up to the lockstep SYNC frame), advances the world, sends the IMU and mocap
// samples and then the replies (sendReplies()), so that the program's next read finds them all.
#pragma once

#include <chrono>
#include <cstdint>
#include <cmath>
#include <memory>

#include "hal/can/can_transport.hpp"
#include "hal/can/lockstep_transport.hpp"
#include "hal/motor/motor_spec.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "sim_host/hil/reply_fault_transport.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "sim_host/simulation/joint_actuation.hpp"

namespace rmpwbc::sim {

enum class CollectResult : std::uint8_t {
  kSync,      // the tick's commands are complete (lockstep)
  kIdle,      // no more frames within the timeout (real-time mode: the tick's frames so far were taken)
  kClosed,    // the robot program closed the bus (it went OFF or exited)
};

// Between the emulated motors and the wire: holds back one motor's reply while hold() is set, to be put on the
// wire later (releaseHeld()): a reply that comes after the program stopped waiting for it.
class LateReplyTransport final : public hal::can::CanTransport {
 public:
  explicit LateReplyTransport(hal::can::CanTransport& inner) : inner_(inner) {}
  void setLateMotor(int motor_id) { late_id_ = motor_id; }
  void hold(bool on) { hold_ = on; }
  hal::can::CanStatus send(const hal::can::CanFrame& frame) override {
    std::uint8_t id = 0;
    if (hold_ && late_id_ >= 0 && hal::motor::replyMotorId(frame, id) == hal::motor::CodecError::kNone &&
        id == late_id_) {
      held_ = frame;
      has_held_ = true;
      return hal::can::CanStatus::kOk;
    }
    return inner_.send(frame);
  }
  hal::can::CanStatus receive(hal::can::CanFrame& frame, std::chrono::microseconds timeout) override {
    return inner_.receive(frame, timeout);
  }
  void releaseHeld() {
    if (has_held_) inner_.send(held_);
    has_held_ = false;
  }
  [[nodiscard]] bool active() const { return late_id_ >= 0; }

 private:
  hal::can::CanTransport& inner_;
  int late_id_ = -1;
  bool hold_ = false;
  bool has_held_ = false;
  hal::can::CanFrame held_{};
};

template <int kJoints>
class ExternalMotorActuation final : public JointActuation<kJoints> {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  using Mapping = std::array<hal::motor::JointMotorMap, static_cast<std::size_t>(kJoints)>;

  ExternalMotorActuation(hal::can::CanTransport& device_side, const Mapping& mapping,
                         const motors::EmulatedMotorSettings& settings = {})
      : transport_(device_side), reply_faults_(device_side), replies_(reply_faults_), mapping_(mapping),
        settings_(settings) {
    motors_ = std::make_unique<motors::EmulatedMotorSet<kJoints>>(replies_, mapping_, settings_);
  }

  // A fresh set of motor controllers at the joints' state, each with one reply queued (as after "enter motor
  // mode"): the state an in-process run starts from (MitBusActuation::reset), so that a hardware-in-the-loop run
  // released at this instant continues exactly as the in-process run does.
  void reset(const JointVector& q, const JointVector& qd) override {
    motors_ = std::make_unique<motors::EmulatedMotorSet<kJoints>>(replies_, mapping_, settings_);
    applyAbsent();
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
      if (status == hal::can::CanStatus::kBusError) {
        takeFramesLeftAtClose();
        return CollectResult::kClosed;
      }
      if (status != hal::can::CanStatus::kOk) continue;
      if (hal::can::isLockstepSync(frame)) {
        ++syncs_;
        if (until_sync) return CollectResult::kSync;
        continue;
      }
      take(frame);
    }
  }

  // The replies; in lockstep followed by the SYNC that closes this period's answer.
  // What the robot program put on the bus, by kind, from the moment watch() was called: what a safe shutdown
  // must look like (damping commands, then "exit motor mode" to every motor) is read back from the bus itself.
  struct BusAccount {
    std::uint64_t damping_commands = 0;       // kp = 0, kd > 0, no feed-forward
    std::uint64_t zero_torque_commands = 0;   // kp = kd = 0
    std::uint64_t other_commands = 0;
    std::array<std::uint32_t, static_cast<std::size_t>(kJoints)> exits{};  // "exit motor mode" per motor
    std::uint64_t commands_after_exit = 0;    // a motor commanded again after it was told to exit: wrong
  };
  void watch() {
    watching_ = true;
    account_ = BusAccount{};
  }
  [[nodiscard]] const BusAccount& account() const { return account_; }
  // Motors that never answer (a motor missing from the bus at start-up).
  void setAbsent(int motor_id) {
    for (int j = 0; j < kJoints; ++j) {
      if (mapping_[static_cast<std::size_t>(j)].motor_id == motor_id) absent_[static_cast<std::size_t>(j)] = true;
    }
    applyAbsent();
  }

  // From now on, every second period this motor's reply is sent after the period's SYNC (lockstep): the program's
  // read of the period misses it (stale), the next period's answer carries it before the fresh one.
  void setLateReplies(int motor_id) { replies_.setLateMotor(motor_id); }
  // From now on this motor's replies report `fault` (reply_fault_transport.hpp); false if no joint has the id.
  bool setReplyFault(int motor_id, ReplyFault fault, double slip = 0.0, std::uint8_t error_code = 0) {
    for (const auto& m : mapping_) {
      if (m.motor_id != motor_id) continue;
      reply_faults_.set(m, fault, slip, error_code);
      return true;
    }
    return false;
  }
  // A bus-off controller: while on, every frame the program sends is lost (the motors never see it and keep their
  // last command) and, as no motor was addressed, no reply goes back. The lockstep SYNC still passes: it is the
  // simulator's clock, not a frame on the emulated bus.
  void setBusOff(bool off) { bus_off_ = off; }
  [[nodiscard]] std::uint64_t framesLost() const { return frames_lost_; }

  // Frames sent as they are (bad-frame injection), before the replies.
  void sendRaw(const hal::can::CanFrame& frame) { transport_.send(frame); }

  void sendReplies(bool lockstep) {
    replies_.hold(replies_.active() && (reply_rounds_++ % 2) == 0);
    motors_->sendReplies();
    replies_.hold(false);
    if (lockstep) {
      hal::can::CanFrame sync;
      sync.id = hal::can::kLockstepSyncId;
      sync.dlc = 0;
      transport_.send(sync);
    }
    replies_.releaseHeld();
  }
  motors::EmulatedMotorSet<kJoints>& motors() { return *motors_; }
  [[nodiscard]] std::uint64_t framesTaken() const { return frames_; }
  [[nodiscard]] std::uint64_t syncs() const { return syncs_; }

 private:
  hal::can::CanTransport& transport_;
  ReplyFaultTransport reply_faults_;  // rewrites one motor's replies on their way to transport_
  LateReplyTransport replies_;        // the motors' side of reply_faults_
  std::uint64_t reply_rounds_ = 0;
  Mapping mapping_;
  motors::EmulatedMotorSettings settings_;
  std::unique_ptr<motors::EmulatedMotorSet<kJoints>> motors_;
  void applyAbsent() {
    for (int j = 0; j < kJoints; ++j) {
      if (absent_[static_cast<std::size_t>(j)]) motors_->motor(j).setResponding(false);
    }
  }

  void take(const hal::can::CanFrame& frame) {
    if (bus_off_) {
      ++frames_lost_;
      return;
    }
    ++frames_;
    account(frame);
    motors_->dispatch(frame);
  }

  // The program closed the bus. A UNIX socket closed while frames for it were still unread reports ECONNRESET to
  // its peer ahead of the frames the peer has not read yet (the program's last ones, e.g. the off sequence it sent
  // just before closing after a bus error): the next receives return those, then the end of the stream. On a CAN
  // bus they were on the wire, so they are taken.
  void takeFramesLeftAtClose() {
    hal::can::CanFrame frame;
    for (int n = 0; n < kMaxFramesLeftAtClose; ++n) {
      const hal::can::CanStatus status = transport_.receive(frame, std::chrono::microseconds{0});
      if (status == hal::can::CanStatus::kBadFrame) continue;
      if (status != hal::can::CanStatus::kOk) return;
      if (!hal::can::isLockstepSync(frame)) take(frame);
    }
  }
  static constexpr int kMaxFramesLeftAtClose = 64 * kJoints;

  void account(const hal::can::CanFrame& frame) {
    if (!watching_) return;
    for (int j = 0; j < kJoints; ++j) {
      const auto& m = mapping_[static_cast<std::size_t>(j)];
      if (m.motor_id != frame.id) continue;
      const hal::motor::SpecialCommand special = hal::motor::classifySpecial(frame);
      if (special == hal::motor::SpecialCommand::kExitMotorMode) {
        ++account_.exits[static_cast<std::size_t>(j)];
      } else if (special == hal::motor::SpecialCommand::kNone) {
        if (account_.exits[static_cast<std::size_t>(j)] > 0) ++account_.commands_after_exit;
        hal::motor::MitCommand c;
        if (hal::motor::unpackCommand(frame, hal::motor::motorSpec(m.type).ranges, c) != hal::motor::CodecError::kNone) return;
        // The protocol's 12-bit steps: kp = 0 and kd = 0 decode exactly, t_ff = 0 to half a step.
        const double t_step = (hal::motor::motorSpec(m.type).ranges.t_max - hal::motor::motorSpec(m.type).ranges.t_min) / 4095.0;
        if (c.kp == 0.0 && c.kd == 0.0) ++account_.zero_torque_commands;
        else if (c.kp == 0.0 && c.kd > 0.0 && std::abs(c.t_ff) <= t_step) ++account_.damping_commands;
        else ++account_.other_commands;
      }
      return;
    }
  }

  std::array<bool, static_cast<std::size_t>(kJoints)> absent_{};
  bool watching_ = false;
  bool bus_off_ = false;
  std::uint64_t frames_lost_ = 0;
  BusAccount account_{};
  std::uint64_t frames_ = 0;
  std::uint64_t syncs_ = 0;
};

}  // namespace rmpwbc::sim
