#include "hal/motor/mit_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::hal::motor {
namespace {

constexpr std::uint8_t kSpecialPrefix = 0xFF;
constexpr std::uint8_t kEnterCode = 0xFC;
constexpr std::uint8_t kExitCode = 0xFD;
constexpr std::uint8_t kZeroCode = 0xFE;
constexpr std::uint16_t kMaxMotorId = 0xFF;  // the reply carries the id in one byte

bool validMotorId(std::uint16_t id) { return id >= 1 && id <= kMaxMotorId && id <= can::kMaxStandardId; }

bool allFinite(const MitCommand& c) {
  return std::isfinite(c.p_des) && std::isfinite(c.v_des) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.t_ff);
}

// Clamps x into [min, max], recording in `clamped` when it had to.
double clampInto(double x, double min, double max, std::uint8_t flag, std::uint8_t& clamped) {
  if (x < min) {
    clamped = static_cast<std::uint8_t>(clamped | flag);
    return min;
  }
  if (x > max) {
    clamped = static_cast<std::uint8_t>(clamped | flag);
    return max;
  }
  return x;
}

void zeroFrame(std::uint16_t id, std::uint8_t dlc, can::CanFrame& frame) {
  frame.id = id;
  frame.dlc = dlc;
  frame.data.fill(0);
}

}  // namespace

const char* toString(CodecError error) {
  switch (error) {
    case CodecError::kNone: return "ok";
    case CodecError::kWrongLength: return "wrong frame length";
    case CodecError::kUnknownId: return "unknown motor id";
    case CodecError::kOutOfRange: return "identifier or range out of range";
    case CodecError::kNonFinite: return "non-finite value in command";
    case CodecError::kSpecialFrame: return "special (mode) frame where a command was expected";
  }
  return "unknown codec error";
}

std::uint32_t toUnsigned(double x, double min, double max, int bits) {
  const double full = static_cast<double>((1u << bits) - 1u);
  const double clamped = std::clamp(x, min, max);
  const double scaled = (clamped - min) * full / (max - min);
  // Round to nearest; the clamp above keeps the result in [0, full] up to rounding, the min() below makes sure.
  const auto u = static_cast<std::uint32_t>(scaled + 0.5);
  return std::min(u, (1u << bits) - 1u);
}

double fromUnsigned(std::uint32_t u, double min, double max, int bits) {
  const double full = static_cast<double>((1u << bits) - 1u);
  return static_cast<double>(u) * (max - min) / full + min;
}

PackResult packCommand(std::uint16_t motor_id, const MitCommand& command, const MitRanges& r,
                       can::CanFrame& frame) {
  PackResult result;
  if (!validMotorId(motor_id)) {
    result.error = CodecError::kOutOfRange;
    return result;
  }
  if (!allFinite(command)) {
    result.error = CodecError::kNonFinite;
    return result;
  }
  const double p = clampInto(command.p_des, r.p_min, r.p_max, kClampedPosition, result.clamped);
  const double v = clampInto(command.v_des, r.v_min, r.v_max, kClampedVelocity, result.clamped);
  const double kp = clampInto(command.kp, r.kp_min, r.kp_max, kClampedKp, result.clamped);
  const double kd = clampInto(command.kd, r.kd_min, r.kd_max, kClampedKd, result.clamped);
  const double t = clampInto(command.t_ff, r.t_min, r.t_max, kClampedTorque, result.clamped);

  const std::uint32_t pu = toUnsigned(p, r.p_min, r.p_max, kPositionBits);
  const std::uint32_t vu = toUnsigned(v, r.v_min, r.v_max, kVelocityBits);
  const std::uint32_t kpu = toUnsigned(kp, r.kp_min, r.kp_max, kGainBits);
  const std::uint32_t kdu = toUnsigned(kd, r.kd_min, r.kd_max, kGainBits);
  const std::uint32_t tu = toUnsigned(t, r.t_min, r.t_max, kTorqueBits);

  zeroFrame(motor_id, kCommandLength, frame);
  frame.data[0] = static_cast<std::uint8_t>(pu >> 8);
  frame.data[1] = static_cast<std::uint8_t>(pu & 0xFF);
  frame.data[2] = static_cast<std::uint8_t>(vu >> 4);
  frame.data[3] = static_cast<std::uint8_t>(((vu & 0xF) << 4) | (kpu >> 8));
  frame.data[4] = static_cast<std::uint8_t>(kpu & 0xFF);
  frame.data[5] = static_cast<std::uint8_t>(kdu >> 4);
  frame.data[6] = static_cast<std::uint8_t>(((kdu & 0xF) << 4) | (tu >> 8));
  frame.data[7] = static_cast<std::uint8_t>(tu & 0xFF);
  return result;
}

PackResult packZeroTorqueCommand(std::uint16_t motor_id, const MitRanges& ranges, can::CanFrame& frame) {
  // p_des and v_des are irrelevant with zero gains. kp and kd decode to exactly 0 (their ranges start at 0);
  // t_ff = 0 is not representable in a symmetric 12-bit range (4095 steps, odd): it decodes to +half a step,
  // 4.4 mN m on an AK80-9, which is the protocol's own floor and far below the joints' dry friction.
  MitCommand zero;
  zero.kp = ranges.kp_min;
  zero.kd = ranges.kd_min;
  return packCommand(motor_id, zero, ranges, frame);
}

CodecError packSpecial(std::uint16_t motor_id, SpecialCommand command, can::CanFrame& frame) {
  if (!validMotorId(motor_id)) return CodecError::kOutOfRange;
  std::uint8_t code = 0;
  switch (command) {
    case SpecialCommand::kEnterMotorMode: code = kEnterCode; break;
    case SpecialCommand::kExitMotorMode: code = kExitCode; break;
    case SpecialCommand::kSetZero: code = kZeroCode; break;
    case SpecialCommand::kNone: return CodecError::kOutOfRange;
  }
  zeroFrame(motor_id, kCommandLength, frame);
  for (int i = 0; i < 7; ++i) frame.data[static_cast<std::size_t>(i)] = kSpecialPrefix;
  frame.data[7] = code;
  return CodecError::kNone;
}

SpecialCommand classifySpecial(const can::CanFrame& frame) {
  if (frame.dlc != kCommandLength) return SpecialCommand::kNone;
  for (int i = 0; i < 7; ++i) {
    if (frame.data[static_cast<std::size_t>(i)] != kSpecialPrefix) return SpecialCommand::kNone;
  }
  switch (frame.data[7]) {
    case kEnterCode: return SpecialCommand::kEnterMotorMode;
    case kExitCode: return SpecialCommand::kExitMotorMode;
    case kZeroCode: return SpecialCommand::kSetZero;
    default: return SpecialCommand::kNone;
  }
}

CodecError unpackCommand(const can::CanFrame& frame, const MitRanges& r, MitCommand& command) {
  if (frame.dlc != kCommandLength) return CodecError::kWrongLength;
  if (classifySpecial(frame) != SpecialCommand::kNone) return CodecError::kSpecialFrame;
  const auto& d = frame.data;
  const std::uint32_t pu = (static_cast<std::uint32_t>(d[0]) << 8) | d[1];
  const std::uint32_t vu = (static_cast<std::uint32_t>(d[2]) << 4) | (d[3] >> 4);
  const std::uint32_t kpu = ((static_cast<std::uint32_t>(d[3]) & 0xF) << 8) | d[4];
  const std::uint32_t kdu = (static_cast<std::uint32_t>(d[5]) << 4) | (d[6] >> 4);
  const std::uint32_t tu = ((static_cast<std::uint32_t>(d[6]) & 0xF) << 8) | d[7];
  command.p_des = fromUnsigned(pu, r.p_min, r.p_max, kPositionBits);
  command.v_des = fromUnsigned(vu, r.v_min, r.v_max, kVelocityBits);
  command.kp = fromUnsigned(kpu, r.kp_min, r.kp_max, kGainBits);
  command.kd = fromUnsigned(kdu, r.kd_min, r.kd_max, kGainBits);
  command.t_ff = fromUnsigned(tu, r.t_min, r.t_max, kTorqueBits);
  return CodecError::kNone;
}

CodecError packReply(const MitReply& reply, const MitRanges& r, can::CanFrame& frame) {
  if (reply.motor_id == 0) return CodecError::kOutOfRange;
  if (!std::isfinite(reply.position) || !std::isfinite(reply.velocity) || !std::isfinite(reply.torque)) {
    return CodecError::kNonFinite;
  }
  const std::uint32_t pu = toUnsigned(reply.position, r.p_min, r.p_max, kPositionBits);
  const std::uint32_t vu = toUnsigned(reply.velocity, r.v_min, r.v_max, kVelocityBits);
  const std::uint32_t tu = toUnsigned(reply.torque, r.t_min, r.t_max, kTorqueBits);
  zeroFrame(kHostId, reply.has_status ? kReplyWithStatusLength : kReplyLength, frame);
  frame.data[0] = reply.motor_id;
  frame.data[1] = static_cast<std::uint8_t>(pu >> 8);
  frame.data[2] = static_cast<std::uint8_t>(pu & 0xFF);
  frame.data[3] = static_cast<std::uint8_t>(vu >> 4);
  frame.data[4] = static_cast<std::uint8_t>(((vu & 0xF) << 4) | (tu >> 8));
  frame.data[5] = static_cast<std::uint8_t>(tu & 0xFF);
  if (reply.has_status) {
    frame.data[6] = reply.temperature;
    frame.data[7] = reply.error_code;
  }
  return CodecError::kNone;
}

CodecError replyMotorId(const can::CanFrame& frame, std::uint8_t& motor_id) {
  if (frame.dlc != kReplyLength && frame.dlc != kReplyWithStatusLength) return CodecError::kWrongLength;
  motor_id = frame.data[0];
  return motor_id == 0 ? CodecError::kUnknownId : CodecError::kNone;
}

CodecError unpackReply(const can::CanFrame& frame, const MitRanges& r, MitReply& reply) {
  std::uint8_t id = 0;
  const CodecError id_error = replyMotorId(frame, id);
  if (id_error != CodecError::kNone) return id_error;
  const auto& d = frame.data;
  const std::uint32_t pu = (static_cast<std::uint32_t>(d[1]) << 8) | d[2];
  const std::uint32_t vu = (static_cast<std::uint32_t>(d[3]) << 4) | (d[4] >> 4);
  const std::uint32_t tu = ((static_cast<std::uint32_t>(d[4]) & 0xF) << 8) | d[5];
  reply.motor_id = id;
  reply.position = fromUnsigned(pu, r.p_min, r.p_max, kPositionBits);
  reply.velocity = fromUnsigned(vu, r.v_min, r.v_max, kVelocityBits);
  reply.velocity_saturated = vu == 0 || vu == (1u << kVelocityBits) - 1u;
  reply.torque = fromUnsigned(tu, r.t_min, r.t_max, kTorqueBits);
  reply.has_status = frame.dlc == kReplyWithStatusLength;
  reply.temperature = reply.has_status ? d[6] : 0;
  reply.error_code = reply.has_status ? d[7] : 0;
  return CodecError::kNone;
}

CodecError unpackReplyFrom(const can::CanFrame& frame, std::uint8_t expected_id, const MitRanges& ranges,
                           MitReply& reply) {
  std::uint8_t id = 0;
  const CodecError id_error = replyMotorId(frame, id);
  if (id_error != CodecError::kNone) return id_error;
  if (id != expected_id) return CodecError::kUnknownId;
  return unpackReply(frame, ranges, reply);
}

}  // namespace rmpwbc::hal::motor
