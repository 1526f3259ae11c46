// Between the emulated motors and the wire: rewrites one motor's replies as a faulty motor controller or encoder
// would send them, so that the robot program's own decoder and checks see the fault (hardware in the loop). The
// motor's physics is untouched: only what it reports is wrong, as with a slipped encoder or a jammed reading.
//
// The MIT reply carries fixed-point fields (position 16 bit, velocity and torque 12 bit) that every code decodes
// to a finite value inside the motor type's range: a NaN cannot be sent. What a broken reading can look like on
// the wire is a field at its full-scale code (0xFFFF / 0xFFF), the value a controller's clamp produces for any
// reading beyond its range.
#pragma once

#include <cstdint>

#include "hal/can/can_transport.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"

namespace rmpwbc::sim {

enum class ReplyFault : std::uint8_t {
  kNone,
  kEncoderSlip,    // the position is off by `slip` (rad at the joint): a slipped or mis-zeroed encoder
  kFullScale,      // position, velocity and torque at their full-scale codes: the nearest thing to NaN
  kTorqueAtLimit,  // the torque at its full-scale code (the motor's limit): a joint pushing against a stop
  kErrorCode,      // the 8-byte reply variant (temperature, error code) with a non-zero error code
  kVelocityFullScale,  // the velocity at its full-scale code (+v_max): a joint at or beyond what the motor reports
};

class ReplyFaultTransport final : public hal::can::CanTransport {
 public:
  explicit ReplyFaultTransport(hal::can::CanTransport& inner) : inner_(inner) {}

  // From now on, `motor`'s replies carry `fault`. `slip` (rad, joint side) for kEncoderSlip; `error_code` for
  // kErrorCode.
  void set(const hal::motor::JointMotorMap& motor, ReplyFault fault, double slip = 0.0, std::uint8_t error_code = 0) {
    motor_ = motor;
    fault_ = fault;
    slip_ = slip;
    error_code_ = error_code;
  }

  hal::can::CanStatus send(const hal::can::CanFrame& frame) override {
    std::uint8_t id = 0;
    if (fault_ == ReplyFault::kNone || hal::motor::replyMotorId(frame, id) != hal::motor::CodecError::kNone ||
        id != motor_.motor_id) {
      return inner_.send(frame);
    }
    hal::can::CanFrame faulty = frame;
    rewrite(faulty);
    return inner_.send(faulty);
  }
  hal::can::CanStatus receive(hal::can::CanFrame& frame, std::chrono::microseconds timeout) override {
    return inner_.receive(frame, timeout);
  }

 private:
  void rewrite(hal::can::CanFrame& frame) const {
    const hal::motor::MitRanges& ranges = hal::motor::mitRanges(motor_.type);
    switch (fault_) {
      case ReplyFault::kNone: return;
      case ReplyFault::kFullScale:
        for (std::size_t i = 1; i <= 5; ++i) frame.data[i] = 0xFF;  // p 0xFFFF, v 0xFFF, t 0xFFF
        return;
      case ReplyFault::kVelocityFullScale:
        frame.data[3] = 0xFF;                                              // v[11:4]
        frame.data[4] = static_cast<std::uint8_t>(frame.data[4] | 0xF0);  // v[3:0]
        return;
      case ReplyFault::kTorqueAtLimit:
        frame.data[4] = static_cast<std::uint8_t>(frame.data[4] | 0x0F);  // t[11:8]
        frame.data[5] = 0xFF;                                              // t[7:0]
        return;
      case ReplyFault::kEncoderSlip:
      case ReplyFault::kErrorCode: {
        hal::motor::MitReply reply;
        if (hal::motor::unpackReply(frame, ranges, reply) != hal::motor::CodecError::kNone) return;
        if (fault_ == ReplyFault::kEncoderSlip) {
          reply.position += hal::motor::motorPositionFromJoint(motor_, slip_) -
                            hal::motor::motorPositionFromJoint(motor_, 0.0);
        } else {
          reply.has_status = true;
          reply.temperature = 30;  // deg C, as the emulated motors report it in the 8-byte variant
          reply.error_code = error_code_;
        }
        hal::motor::packReply(reply, ranges, frame);
        return;
      }
    }
  }

  hal::can::CanTransport& inner_;
  hal::motor::JointMotorMap motor_{};
  ReplyFault fault_ = ReplyFault::kNone;
  double slip_ = 0.0;
  std::uint8_t error_code_ = 0;
};

}  // namespace rmpwbc::sim
