// The MIT-mode CAN protocol of the T-motor AK series and the Mini Cheetah motor controller, as pure functions.
//
// Command (host -> motor, standard id = motor id, 8 bytes), big-endian bit fields in this order:
//   p_des 16 bit | v_des 12 bit | kp 12 bit | kd 12 bit | t_ff 12 bit
//   byte 0: p[15:8]   byte 1: p[7:0]    byte 2: v[11:4]   byte 3: v[3:0] kp[11:8]
//   byte 4: kp[7:0]   byte 5: kd[11:4]  byte 6: kd[3:0] t[11:8]   byte 7: t[7:0]
// Reply (motor -> host, 6 bytes; newer T-motor firmware 8 bytes):
//   byte 0: motor id  byte 1: p[15:8]  byte 2: p[7:0]  byte 3: v[11:4]  byte 4: v[3:0] t[11:8]  byte 5: t[7:0]
//   [byte 6: temperature (deg C, as sent)  byte 7: error code (0 = none)]
// Special frames (8 bytes, id = motor id): 0xFF x7 then 0xFC enter motor mode, 0xFD exit, 0xFE set zero.
//
// Scaling: u = (x - min) (2^bits - 1) / (max - min) after clamping x to [min, max]; x = u (max - min) /
// (2^bits - 1) + min. We round to nearest when packing (the reference firmware truncates; both decode with the
// same formula, rounding halves the worst-case error to half a step).
//
// Everything here is allocation-free, exception-free and returns errors as values.
#pragma once

#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/motor/motor_spec.hpp"

namespace rmpwbc::hal::motor {

inline constexpr int kPositionBits = 16;
inline constexpr int kVelocityBits = 12;
inline constexpr int kGainBits = 12;
inline constexpr int kTorqueBits = 12;
inline constexpr std::uint8_t kCommandLength = 8;
inline constexpr std::uint8_t kReplyLength = 6;
inline constexpr std::uint8_t kReplyWithStatusLength = 8;
// Replies are sent to the host's id (0 on the motors we use); the motor is told apart by data byte 0.
inline constexpr std::uint16_t kHostId = 0;

enum class CodecError : std::uint8_t {
  kNone = 0,
  kWrongLength,    // a frame of a length the protocol does not define (reply not 6/8 bytes, command not 8)
  kUnknownId,      // the frame names a motor that is not the expected one / not on this bus
  kOutOfRange,     // an identifier outside 1..255 (a reply carries the id in one byte), or a bad range table
  kNonFinite,      // NaN or infinity in a command (cannot be clamped to anything meaningful)
  kSpecialFrame,   // a special (mode) frame where a command was expected
};

const char* toString(CodecError error);

// Output-shaft values of one MIT-mode command.
struct MitCommand {
  double p_des = 0.0;
  double v_des = 0.0;
  double kp = 0.0;
  double kd = 0.0;
  double t_ff = 0.0;
};

// Bits of PackResult::clamped: which fields were outside their range and were clamped before packing.
enum ClampedField : std::uint8_t {
  kClampedNone = 0,
  kClampedPosition = 1u << 0,
  kClampedVelocity = 1u << 1,
  kClampedKp = 1u << 2,
  kClampedKd = 1u << 3,
  kClampedTorque = 1u << 4,
};

struct PackResult {
  CodecError error = CodecError::kNone;
  std::uint8_t clamped = kClampedNone;  // not an error: the protocol requires clamping; the driver counts it
  [[nodiscard]] bool ok() const { return error == CodecError::kNone; }
};

// Output-shaft values of one reply.
struct MitReply {
  std::uint8_t motor_id = 0;
  double position = 0.0;
  double velocity = 0.0;
  double torque = 0.0;
  // The velocity field sits at its lowest or highest code (0 or 0xFFF): the motor clamped a reading at or
  // beyond +-v_max before packing it, so the true velocity is only known to be at least that fast (or the
  // reading is broken). `velocity` then holds the range's edge, not the joint's velocity.
  bool velocity_saturated = false;
  bool has_status = false;          // the 8-byte variant
  std::uint8_t temperature = 0;     // deg C as sent, valid when has_status
  std::uint8_t error_code = 0;      // 0 = no fault, valid when has_status
};

enum class SpecialCommand : std::uint8_t { kNone = 0, kEnterMotorMode, kExitMotorMode, kSetZero };

// Scaling primitives (exposed for tests and for the emulator).
std::uint32_t toUnsigned(double x, double min, double max, int bits);      // clamps; x must be finite
double fromUnsigned(std::uint32_t u, double min, double max, int bits);
constexpr double quantizationStep(double min, double max, int bits) {
  return (max - min) / static_cast<double>((1u << bits) - 1u);
}

// Host side.
PackResult packCommand(std::uint16_t motor_id, const MitCommand& command, const MitRanges& ranges,
                       can::CanFrame& frame);
// The zero-torque command (kp = kd = t_ff = 0): the motor applies no torque whatever its state.
PackResult packZeroTorqueCommand(std::uint16_t motor_id, const MitRanges& ranges, can::CanFrame& frame);
CodecError packSpecial(std::uint16_t motor_id, SpecialCommand command, can::CanFrame& frame);
// Decodes any well-formed reply; the caller maps reply.motor_id to a joint.
CodecError unpackReply(const can::CanFrame& frame, const MitRanges& ranges, MitReply& reply);
// Decodes a reply that must come from `expected_id`; kUnknownId otherwise.
CodecError unpackReplyFrom(const can::CanFrame& frame, std::uint8_t expected_id, const MitRanges& ranges,
                           MitReply& reply);
// The motor id a reply frame claims (checks the length only).
CodecError replyMotorId(const can::CanFrame& frame, std::uint8_t& motor_id);

// Motor side (used by the emulated motor controllers).
SpecialCommand classifySpecial(const can::CanFrame& frame);
CodecError unpackCommand(const can::CanFrame& frame, const MitRanges& ranges, MitCommand& command);
CodecError packReply(const MitReply& reply, const MitRanges& ranges, can::CanFrame& frame);

}  // namespace rmpwbc::hal::motor
