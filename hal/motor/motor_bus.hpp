// The driver for a set of MIT-mode motors on one CAN transport, with an explicit lifecycle in the manner of a
// ros2_control hardware component:
//
//   kUnconfigured --configure()--> kInactive --activate()--> kActive --deactivate()--> kInactive
//        any state: a transport failure --> kFault --recover()--> kInactive
//
// configure()  validates the joint mapping (no bus traffic).
// activate()   drains stale replies, sends "enter motor mode" to every motor and then, at once, a zero-torque
//              command: the motors remember their last command across a disable (data sheet quirk), and we do
//              not want a stale high-gain command to run when the motor wakes up. It does not wait for the
//              replies (the simulator steps the motors only between our calls); the first read() collects them
//              and marks any motor that did not answer as stale.
// read()       collects replies: waits up to `reply_timeout` per frame while some motor has not answered yet,
//              then drains whatever else is queued without waiting (bounded); the newest reply per motor wins.
//              A motor with no reply this tick keeps its last value and gets kFaultJointStale; a reply with a
//              non-zero error code gives kFaultJointReported; a reply whose velocity field is at its full-scale
//              code gives kFaultJointVelocitySaturated (the controller's sensor monitor checks it against the position).
// write()      converts each joint command to its motor's output side, clamps, packs and sends one frame per
//              motor. A disabled joint, or one whose command is not finite, is sent the zero-torque command.
// deactivate() sends zero torque, then "exit motor mode", to every motor.
// recover()    from kFault: best-effort zero torque and exit motor mode to every motor, then kInactive if the
//              transport accepted the frames (activate() again to resume), else stays in kFault.
// sendSafeOff() zero torque, then exit motor mode, to one motor, in any configured state: the building block of
//              the retried off sequence after a bus fault (safe_off_recovery.hpp), which counts the motor's
//              replies (diagnostics().replies) to know that the exit arrived.
//
// read() and write() allocate nothing, throw nothing and make at most a bounded number of transport calls.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/can/can_transport.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"

namespace rmpwbc::hal::motor {

enum class MotorBusState : std::uint8_t { kUnconfigured = 0, kInactive, kActive, kFault };

// Zero is success (the loop runner's convention for status enums).
enum class MotorBusStatus : std::uint8_t {
  kOk = 0,
  kStale,          // read: at least one motor did not answer this tick
  kMotorFault,     // read: at least one motor reported an error code
  kBusError,       // the transport failed; the bus is now in kFault
  kWrongState,     // the call is not allowed in the current lifecycle state
  kConfigError,    // configure: the mapping is invalid (see mappingError())
  kBadCommand,     // write: a command was not finite; that motor was sent zero torque instead
};

inline const char* toString(MotorBusStatus status) {
  switch (status) {
    case MotorBusStatus::kOk: return "ok";
    case MotorBusStatus::kStale: return "a motor did not answer";
    case MotorBusStatus::kMotorFault: return "a motor reported an error code";
    case MotorBusStatus::kBusError: return "CAN transport error";
    case MotorBusStatus::kWrongState: return "not allowed in this lifecycle state";
    case MotorBusStatus::kConfigError: return "invalid joint mapping";
    case MotorBusStatus::kBadCommand: return "non-finite joint command replaced by zero torque";
  }
  return "unknown motor bus status";
}

inline const char* toString(MotorBusState state) {
  switch (state) {
    case MotorBusState::kUnconfigured: return "unconfigured";
    case MotorBusState::kInactive: return "inactive";
    case MotorBusState::kActive: return "active";
    case MotorBusState::kFault: return "fault";
  }
  return "unknown";
}

struct MotorBusSettings {
  // How long read() waits for each missing reply. At 1 Mbit/s six replies take well under 1 ms.
  std::chrono::microseconds reply_timeout{200};
  // Bound on frames read() drains per call, as a multiple of the motor count (replies to special frames,
  // duplicates and foreign traffic all count).
  int max_frames_per_motor = 4;
  // If >= 0, only frames with this CAN id are taken as replies (the Mini Cheetah controller answers on id 0);
  // others are counted as foreign. -1 accepts any id and tells motors apart by data byte 0 alone.
  int reply_can_id = -1;
};

template <int kJoints>
struct MotorBusDiagnostics {
  std::uint64_t frames_sent = 0;
  std::uint64_t replies_received = 0;
  std::uint64_t unknown_id_frames = 0;    // replies naming a motor not on this bus
  std::uint64_t malformed_frames = 0;     // wrong length etc.
  std::uint64_t stale_joint_reads = 0;    // joint-ticks without a reply
  std::uint64_t clamped_commands = 0;     // commands clamped to the protocol's range
  std::uint64_t rejected_commands = 0;    // non-finite commands replaced by zero torque
  std::uint64_t transport_errors = 0;
  CodecError last_codec_error = CodecError::kNone;
  can::CanStatus last_transport_status = can::CanStatus::kOk;
  std::array<std::uint32_t, kJoints> consecutive_stale{};  // ticks since each motor last answered
  std::array<std::uint64_t, kJoints> stale_reads{};        // per motor: ticks without a reply (timeouts)
  std::array<std::uint64_t, kJoints> replies{};            // per motor: replies accepted
  std::array<std::uint64_t, kJoints> velocity_saturated{}; // per motor: replies with the velocity at full scale
  std::array<std::uint64_t, kJoints> clamped{};            // per motor: commands with a field clamped
  std::array<std::uint8_t, kJoints> temperature{};         // last reported, 8-byte replies only
  std::array<std::uint8_t, kJoints> error_code{};          // last reported, 8-byte replies only
};

template <int kJoints>
class MotorBus {
  static_assert(kJoints > 0, "a motor bus needs at least one motor");

 public:
  using Mapping = std::array<JointMotorMap, static_cast<std::size_t>(kJoints)>;

  MotorBus(can::CanTransport& transport, const Mapping& mapping, MotorBusSettings settings = {})
      : transport_(transport), mapping_(mapping), settings_(settings) {
    for (std::size_t j = 0; j < mapping_.size(); ++j) ranges_[j] = &mitRanges(mapping_[j].type);
  }

  MotorBusStatus configure() {
    if (state_ == MotorBusState::kActive) return MotorBusStatus::kWrongState;
    mapping_error_ = validateMapping(mapping_, bad_joint_);
    if (mapping_error_ != MappingError::kNone) {
      state_ = MotorBusState::kUnconfigured;
      return MotorBusStatus::kConfigError;
    }
    for (std::size_t j = 0; j < mapping_.size(); ++j) ranges_[j] = &mitRanges(mapping_[j].type);
    state_ = MotorBusState::kInactive;
    return MotorBusStatus::kOk;
  }

  MotorBusStatus activate() {
    if (state_ != MotorBusState::kInactive) return MotorBusStatus::kWrongState;
    drain();
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      if (!sendSpecial(j, SpecialCommand::kEnterMotorMode) || !sendZeroTorque(j)) return enterFault();
      diagnostics_.consecutive_stale[j] = 0;
      has_reply_[j] = false;
    }
    state_ = MotorBusState::kActive;
    return MotorBusStatus::kOk;
  }

  MotorBusStatus deactivate() {
    if (state_ != MotorBusState::kActive) return MotorBusStatus::kWrongState;
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      if (!sendZeroTorque(j) || !sendSpecial(j, SpecialCommand::kExitMotorMode)) return enterFault();
    }
    state_ = MotorBusState::kInactive;
    return MotorBusStatus::kOk;
  }

  MotorBusStatus recover() {
    if (state_ != MotorBusState::kFault) return MotorBusStatus::kWrongState;
    bool all_sent = true;
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      all_sent = sendZeroTorque(j) && all_sent;
      all_sent = sendSpecial(j, SpecialCommand::kExitMotorMode) && all_sent;
    }
    if (!all_sent) return MotorBusStatus::kBusError;
    state_ = MotorBusState::kInactive;
    return MotorBusStatus::kOk;
  }

  // Start-up check that every motor is there, without enabling any: sends "exit motor mode" (which a motor
  // answers with its state and which leaves it off) to each motor and collects replies, waiting at most
  // `timeout` for each next one. `answered[j]` tells which did; the replies also set the joints' last-known
  // state. Inactive only. kStale when some motor stayed silent.
  MotorBusStatus probe(std::chrono::microseconds timeout, std::array<bool, static_cast<std::size_t>(kJoints)>& answered) {
    answered.fill(false);
    if (state_ != MotorBusState::kInactive) return MotorBusStatus::kWrongState;
    drain();
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      if (!sendSpecial(j, SpecialCommand::kExitMotorMode)) return enterFault();
    }
    int missing = kJoints;
    const int max_frames = kJoints * settings_.max_frames_per_motor;
    for (int n = 0; n < max_frames && missing > 0; ++n) {
      can::CanFrame received;
      const can::CanStatus status = transport_.receive(received, timeout);
      diagnostics_.last_transport_status = status;
      if (status == can::CanStatus::kTimeout) break;
      if (status == can::CanStatus::kBusError) {
        ++diagnostics_.transport_errors;
        return enterFault();
      }
      if (status != can::CanStatus::kOk) {
        ++diagnostics_.malformed_frames;
        continue;
      }
      const int joint = acceptReply(received);
      if (joint >= 0 && !answered[static_cast<std::size_t>(joint)]) {
        answered[static_cast<std::size_t>(joint)] = true;
        --missing;
      }
    }
    return missing == 0 ? MotorBusStatus::kOk : MotorBusStatus::kStale;
  }

  // Reads (and counts) the replies still on their way, waiting at most `timeout` for each next one, bounded as
  // read() is: after deactivate(), so that the replies to the last frames are accounted for before the bus closes.
  int collectReplies(std::chrono::microseconds timeout) {
    const int max_frames = kJoints * settings_.max_frames_per_motor;
    int n = 0;
    for (; n < max_frames; ++n) {
      can::CanFrame received;
      const can::CanStatus status = transport_.receive(received, timeout);
      if (status == can::CanStatus::kBadFrame) {
        ++diagnostics_.malformed_frames;
        continue;
      }
      if (status != can::CanStatus::kOk) break;
      acceptReply(received);
    }
    return n;
  }

  // Zero torque, then "exit motor mode", to one joint's motor; returns how many of the two frames the transport
  // accepted (the exit is sent even when the zero-torque frame failed: it is the one that switches the motor
  // off). A motor answers each frame it receives with one reply, so after both were accepted two more replies
  // from it mean that the exit arrived. Not in kUnconfigured (the mapping is unchecked). Never changes the state.
  int sendSafeOff(int joint) {
    if (state_ == MotorBusState::kUnconfigured || joint < 0 || joint >= kJoints) return 0;
    const auto j = static_cast<std::size_t>(joint);
    int accepted = sendZeroTorque(j) ? 1 : 0;
    if (sendSpecial(j, SpecialCommand::kExitMotorMode)) ++accepted;
    return accepted;
  }

  // Discards the frames already queued (bounded, no waiting): replies to commands from before a new exchange.
  void drainReplies() { drain(); }

  // Sets the current position of one motor as its zero (calibration; inactive only). The motor is busy for
  // about 1.5 s afterwards (data sheet).
  MotorBusStatus setZero(int joint) {
    if (state_ != MotorBusState::kInactive || joint < 0 || joint >= kJoints) return MotorBusStatus::kWrongState;
    return sendSpecial(static_cast<std::size_t>(joint), SpecialCommand::kSetZero) ? MotorBusStatus::kOk
                                                                                    : enterFault();
  }

  MotorBusStatus read(io::SensorFrame<kJoints>& frame) {
    constexpr std::uint32_t kOurFlags =
        io::kFaultJointStale | io::kFaultJointReported | io::kFaultBusError | io::kFaultJointVelocitySaturated;
    frame.fault_flags &= ~kOurFlags;
    if (state_ != MotorBusState::kActive && state_ != MotorBusState::kFault) {
      markAllStale(frame);
      return MotorBusStatus::kWrongState;
    }

    std::array<bool, static_cast<std::size_t>(kJoints)> fresh{};
    int missing = kJoints;
    bool transport_failed = false;
    const int max_frames = kJoints * settings_.max_frames_per_motor;
    for (int n = 0; n < max_frames; ++n) {
      // Wait only while a motor has not answered; afterwards just empty the queue so that the next tick starts
      // from the newest replies.
      const auto timeout = missing > 0 ? settings_.reply_timeout : std::chrono::microseconds{0};
      can::CanFrame received;
      const can::CanStatus status = transport_.receive(received, timeout);
      diagnostics_.last_transport_status = status;
      if (status == can::CanStatus::kTimeout) break;
      if (status == can::CanStatus::kBusError) {
        ++diagnostics_.transport_errors;
        transport_failed = true;
        break;
      }
      if (status == can::CanStatus::kBadFrame) {
        ++diagnostics_.malformed_frames;
        continue;
      }
      const int joint = acceptReply(received);
      if (joint >= 0 && !fresh[static_cast<std::size_t>(joint)]) {
        fresh[static_cast<std::size_t>(joint)] = true;
        --missing;
      }
    }

    bool any_stale = false;
    bool any_reported = false;
    for (std::size_t j = 0; j < fresh.size(); ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      std::uint32_t flags = io::kFaultNone;
      if (fresh[j]) {
        diagnostics_.consecutive_stale[j] = 0;
      } else {
        flags |= io::kFaultJointStale;
        ++diagnostics_.consecutive_stale[j];
        ++diagnostics_.stale_joint_reads;
        ++diagnostics_.stale_reads[j];
        any_stale = true;
      }
      if (diagnostics_.error_code[j] != 0) {
        flags |= io::kFaultJointReported;
        any_reported = true;
      }
      // Only this tick's reply says anything about the velocity now; a stale joint keeps no saturation flag.
      if (fresh[j] && velocity_saturated_[j]) flags |= io::kFaultJointVelocitySaturated;
      frame.joint_position[row] = joint_position_[j];
      frame.joint_velocity[row] = joint_velocity_[j];
      frame.joint_torque[row] = joint_torque_[j];
      frame.joint_fault[row] = flags;
      frame.fault_flags |= flags;
    }
    if (transport_failed) {
      frame.fault_flags |= io::kFaultBusError;
      enterFault();
      return MotorBusStatus::kBusError;
    }
    if (any_reported) return MotorBusStatus::kMotorFault;
    if (any_stale) return MotorBusStatus::kStale;
    return MotorBusStatus::kOk;
  }

  MotorBusStatus write(const io::CommandFrame<kJoints>& command) {
    if (state_ != MotorBusState::kActive) {
      // In a fault the motors get zero torque whatever was asked (best effort, the transport may be gone).
      if (state_ == MotorBusState::kFault) {
        for (std::size_t j = 0; j < mapping_.size(); ++j) static_cast<void>(sendZeroTorque(j));
      }
      return MotorBusStatus::kWrongState;
    }
    bool rejected = false;
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      const io::JointCommand& c = command.joints[j];
      bool sent = false;
      if (!c.enable) {
        sent = sendZeroTorque(j);
      } else {
        const JointMotorMap& m = mapping_[j];
        MitCommand mit;
        mit.p_des = motorPositionFromJoint(m, c.q_des);
        mit.v_des = motorVelocityFromJoint(m, c.qd_des);
        mit.kp = motorGainFromJoint(m, c.kp);
        mit.kd = motorGainFromJoint(m, c.kd);
        mit.t_ff = motorTorqueFromJoint(m, c.tau_ff);
        can::CanFrame frame;
        const PackResult packed = packCommand(m.motor_id, mit, *ranges_[j], frame);
        if (packed.ok()) {
          if (packed.clamped != kClampedNone) {
            ++diagnostics_.clamped_commands;
            ++diagnostics_.clamped[j];
          }
          sent = sendFrame(frame);
        } else {
          diagnostics_.last_codec_error = packed.error;
          ++diagnostics_.rejected_commands;
          rejected = true;
          sent = sendZeroTorque(j);
        }
      }
      if (!sent) return enterFault();
    }
    return rejected ? MotorBusStatus::kBadCommand : MotorBusStatus::kOk;
  }

  [[nodiscard]] MotorBusState state() const { return state_; }
  [[nodiscard]] const MotorBusDiagnostics<kJoints>& diagnostics() const { return diagnostics_; }
  [[nodiscard]] const Mapping& mapping() const { return mapping_; }
  [[nodiscard]] MappingError mappingError() const { return mapping_error_; }
  [[nodiscard]] int badJoint() const { return bad_joint_; }
  // Whether a joint has answered at least once since activate().
  [[nodiscard]] bool hasReply(int joint) const { return has_reply_[static_cast<std::size_t>(joint)]; }

 private:
  MotorBusStatus enterFault() {
    state_ = MotorBusState::kFault;
    return MotorBusStatus::kBusError;
  }

  bool sendFrame(const can::CanFrame& frame) {
    const can::CanStatus status = transport_.send(frame);
    diagnostics_.last_transport_status = status;
    if (status != can::CanStatus::kOk) {
      ++diagnostics_.transport_errors;
      return false;
    }
    ++diagnostics_.frames_sent;
    return true;
  }

  bool sendZeroTorque(std::size_t j) {
    can::CanFrame frame;
    if (!packZeroTorqueCommand(mapping_[j].motor_id, *ranges_[j], frame).ok()) return false;
    return sendFrame(frame);
  }

  bool sendSpecial(std::size_t j, SpecialCommand special) {
    can::CanFrame frame;
    if (packSpecial(mapping_[j].motor_id, special, frame) != CodecError::kNone) return false;
    return sendFrame(frame);
  }

  // Decodes one reply into the joint's last-known state. Returns the joint index, or -1 for a frame that is
  // not a reply from one of our motors.
  int acceptReply(const can::CanFrame& frame) {
    if (settings_.reply_can_id >= 0 && frame.id != settings_.reply_can_id) {
      ++diagnostics_.unknown_id_frames;
      return -1;
    }
    std::uint8_t id = 0;
    const CodecError id_error = replyMotorId(frame, id);
    if (id_error != CodecError::kNone) {
      diagnostics_.last_codec_error = id_error;
      if (id_error == CodecError::kWrongLength) {
        ++diagnostics_.malformed_frames;
      } else {
        ++diagnostics_.unknown_id_frames;
      }
      return -1;
    }
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      if (mapping_[j].motor_id != id) continue;
      MitReply reply;
      const CodecError error = unpackReply(frame, *ranges_[j], reply);
      if (error != CodecError::kNone) {
        diagnostics_.last_codec_error = error;
        ++diagnostics_.malformed_frames;
        return -1;
      }
      const JointMotorMap& m = mapping_[j];
      joint_position_[j] = jointPositionFromMotor(m, reply.position);
      joint_velocity_[j] = jointVelocityFromMotor(m, reply.velocity);
      joint_torque_[j] = jointTorqueFromMotor(m, reply.torque);
      velocity_saturated_[j] = reply.velocity_saturated;
      if (reply.velocity_saturated) ++diagnostics_.velocity_saturated[j];
      if (reply.has_status) {
        diagnostics_.temperature[j] = reply.temperature;
        diagnostics_.error_code[j] = reply.error_code;
      } else {
        diagnostics_.error_code[j] = 0;
      }
      has_reply_[j] = true;
      ++diagnostics_.replies_received;
      ++diagnostics_.replies[j];
      return static_cast<int>(j);
    }
    diagnostics_.last_codec_error = CodecError::kUnknownId;
    ++diagnostics_.unknown_id_frames;
    return -1;
  }

  void drain() {
    const int max_frames = kJoints * settings_.max_frames_per_motor;
    can::CanFrame frame;
    for (int n = 0; n < max_frames; ++n) {
      if (transport_.receive(frame, std::chrono::microseconds{0}) != can::CanStatus::kOk) break;
    }
  }

  void markAllStale(io::SensorFrame<kJoints>& frame) {
    for (std::size_t j = 0; j < mapping_.size(); ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      frame.joint_position[row] = joint_position_[j];
      frame.joint_velocity[row] = joint_velocity_[j];
      frame.joint_torque[row] = joint_torque_[j];
      frame.joint_fault[row] = io::kFaultJointStale;
    }
    frame.fault_flags |= io::kFaultJointStale;
  }

  can::CanTransport& transport_;
  Mapping mapping_;
  MotorBusSettings settings_;
  std::array<const MitRanges*, static_cast<std::size_t>(kJoints)> ranges_{};
  MotorBusState state_ = MotorBusState::kUnconfigured;
  MappingError mapping_error_ = MappingError::kNone;
  int bad_joint_ = -1;
  std::array<double, static_cast<std::size_t>(kJoints)> joint_position_{};
  std::array<double, static_cast<std::size_t>(kJoints)> joint_velocity_{};
  std::array<double, static_cast<std::size_t>(kJoints)> joint_torque_{};
  std::array<bool, static_cast<std::size_t>(kJoints)> has_reply_{};
  std::array<bool, static_cast<std::size_t>(kJoints)> velocity_saturated_{};  // of each motor's newest reply
  MotorBusDiagnostics<kJoints> diagnostics_;
};

}  // namespace rmpwbc::hal::motor
