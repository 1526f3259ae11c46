// The MIT-mode codec: exact byte layout, round trips within half a quantization step for every motor type,
// clamping, special frames, malformed frames, random-byte robustness, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "hal/motor/mit_protocol.hpp"
#include "hal/motor/motor_spec.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::motor;
using rmpwbc::hal::can::CanFrame;

constexpr std::uint64_t kSeed = 20261213;
const MotorType kAllTypes[] = {MotorType::kAk80_9, MotorType::kAk60_6, MotorType::kMiniCheetah,
                               MotorType::kAk80_9V1, MotorType::kAk60_6V1};

// Half a step plus floating-point slack.
double halfStep(double min, double max, int bits) { return 0.5 * quantizationStep(min, max, bits) + 1e-12; }

TEST(MitProtocol, RangesFollowTheDataSheet) {
  const MitRanges& ak80 = mitRanges(MotorType::kAk80_9);
  EXPECT_DOUBLE_EQ(ak80.p_max, 12.5);
  EXPECT_DOUBLE_EQ(ak80.v_max, 25.64);
  EXPECT_DOUBLE_EQ(ak80.t_max, 18.0);
  EXPECT_DOUBLE_EQ(ak80.kp_max, 500.0);
  EXPECT_DOUBLE_EQ(ak80.kd_max, 5.0);
  EXPECT_DOUBLE_EQ(mitRanges(MotorType::kAk60_6).v_max, 50.0);
  EXPECT_DOUBLE_EQ(mitRanges(MotorType::kAk60_6).t_max, 15.0);
  EXPECT_DOUBLE_EQ(mitRanges(MotorType::kAk80_9V1).v_max, 22.5);
  EXPECT_DOUBLE_EQ(mitRanges(MotorType::kAk60_6V1).v_max, 45.0);
  EXPECT_DOUBLE_EQ(mitRanges(MotorType::kMiniCheetah).v_max, 65.0);
  EXPECT_DOUBLE_EQ(motorSpec(MotorType::kAk80_9).peakOutputTorque(), 18.0);
  EXPECT_DOUBLE_EQ(motorSpec(MotorType::kAk60_6).peakOutputTorque(), 9.0);
}

TEST(MitProtocol, CommandByteLayoutIsBigEndianInFieldOrder) {
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  MitCommand c;
  c.p_des = fromUnsigned(0x1234, r.p_min, r.p_max, 16);
  c.v_des = fromUnsigned(0xABC, r.v_min, r.v_max, 12);
  c.kp = fromUnsigned(0x567, r.kp_min, r.kp_max, 12);
  c.kd = fromUnsigned(0x89A, r.kd_min, r.kd_max, 12);
  c.t_ff = fromUnsigned(0xDEF, r.t_min, r.t_max, 12);
  CanFrame f;
  const PackResult result = packCommand(0x12, c, r, f);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.clamped, kClampedNone);
  EXPECT_EQ(f.id, 0x12);
  EXPECT_EQ(f.dlc, 8);
  const std::uint8_t expected[8] = {0x12, 0x34, 0xAB, 0xC5, 0x67, 0x89, 0xAD, 0xEF};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
}

TEST(MitProtocol, ReplyByteLayout) {
  const MitRanges& r = mitRanges(MotorType::kAk60_6);
  MitReply reply;
  reply.motor_id = 7;
  reply.position = fromUnsigned(0xBEEF, r.p_min, r.p_max, 16);
  reply.velocity = fromUnsigned(0x123, r.v_min, r.v_max, 12);
  reply.torque = fromUnsigned(0xFED, r.t_min, r.t_max, 12);
  CanFrame f;
  ASSERT_EQ(packReply(reply, r, f), CodecError::kNone);
  EXPECT_EQ(f.dlc, 6);
  EXPECT_EQ(f.id, kHostId);
  const std::uint8_t expected[6] = {0x07, 0xBE, 0xEF, 0x12, 0x3F, 0xED};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << "byte " << i;
}

TEST(MitProtocol, CommandRoundTripWithinHalfAStepForEveryMotorType) {
  std::mt19937_64 rng(kSeed);
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  for (MotorType type : kAllTypes) {
    const MitRanges& r = mitRanges(type);
    std::uniform_real_distribution<double> p(r.p_min, r.p_max), v(r.v_min, r.v_max), kp(r.kp_min, r.kp_max),
        kd(r.kd_min, r.kd_max), t(r.t_min, r.t_max);
    for (int i = 0; i < 5000; ++i) {
      MitCommand c;
      c.p_des = p(rng);
      c.v_des = v(rng);
      c.kp = kp(rng);
      c.kd = kd(rng);
      c.t_ff = t(rng);
      CanFrame f;
      ASSERT_TRUE(packCommand(3, c, r, f).ok());
      MitCommand d;
      ASSERT_EQ(unpackCommand(f, r, d), CodecError::kNone);
      EXPECT_LE(std::abs(d.p_des - c.p_des), halfStep(r.p_min, r.p_max, 16)) << toString(type);
      EXPECT_LE(std::abs(d.v_des - c.v_des), halfStep(r.v_min, r.v_max, 12)) << toString(type);
      EXPECT_LE(std::abs(d.kp - c.kp), halfStep(r.kp_min, r.kp_max, 12)) << toString(type);
      EXPECT_LE(std::abs(d.kd - c.kd), halfStep(r.kd_min, r.kd_max, 12)) << toString(type);
      EXPECT_LE(std::abs(d.t_ff - c.t_ff), halfStep(r.t_min, r.t_max, 12)) << toString(type);
      // Decoding and re-encoding is the identity on the wire.
      CanFrame again;
      ASSERT_TRUE(packCommand(3, d, r, again).ok());
      EXPECT_TRUE(again == f);
    }
  }
}

TEST(MitProtocol, ReplyRoundTripWithinHalfAStepForEveryMotorTypeBothVariants) {
  std::mt19937_64 rng(kSeed + 1);
  SCOPED_TRACE(testing::Message() << "seed " << kSeed + 1);
  for (MotorType type : kAllTypes) {
    const MitRanges& r = mitRanges(type);
    std::uniform_real_distribution<double> p(r.p_min, r.p_max), v(r.v_min, r.v_max), t(r.t_min, r.t_max);
    std::uniform_int_distribution<int> byte(0, 255), id(1, 255);
    for (int i = 0; i < 5000; ++i) {
      MitReply reply;
      reply.motor_id = static_cast<std::uint8_t>(id(rng));
      reply.position = p(rng);
      reply.velocity = v(rng);
      reply.torque = t(rng);
      reply.has_status = (i % 2) == 1;
      reply.temperature = static_cast<std::uint8_t>(byte(rng));
      reply.error_code = static_cast<std::uint8_t>(byte(rng));
      CanFrame f;
      ASSERT_EQ(packReply(reply, r, f), CodecError::kNone);
      EXPECT_EQ(f.dlc, reply.has_status ? 8 : 6);
      MitReply d;
      ASSERT_EQ(unpackReplyFrom(f, reply.motor_id, r, d), CodecError::kNone);
      EXPECT_EQ(d.motor_id, reply.motor_id);
      EXPECT_LE(std::abs(d.position - reply.position), halfStep(r.p_min, r.p_max, 16));
      EXPECT_LE(std::abs(d.velocity - reply.velocity), halfStep(r.v_min, r.v_max, 12));
      EXPECT_LE(std::abs(d.torque - reply.torque), halfStep(r.t_min, r.t_max, 12));
      EXPECT_EQ(d.has_status, reply.has_status);
      if (reply.has_status) {
        EXPECT_EQ(d.temperature, reply.temperature);
        EXPECT_EQ(d.error_code, reply.error_code);
      }
    }
  }
}

TEST(MitProtocol, ValuesBeyondTheRangeAreClampedBeforePacking) {
  for (MotorType type : kAllTypes) {
    const MitRanges& r = mitRanges(type);
    CanFrame f;
    MitCommand d;
    const MitCommand high{r.p_max + 3.0, r.v_max * 2.0, r.kp_max + 1.0, r.kd_max + 10.0, r.t_max + 0.5};
    PackResult result = packCommand(1, high, r, f);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.clamped,
              kClampedPosition | kClampedVelocity | kClampedKp | kClampedKd | kClampedTorque);
    ASSERT_EQ(unpackCommand(f, r, d), CodecError::kNone);
    EXPECT_NEAR(d.p_des, r.p_max, 1e-12);
    EXPECT_NEAR(d.v_des, r.v_max, 1e-12);
    EXPECT_NEAR(d.kp, r.kp_max, 1e-12);
    EXPECT_NEAR(d.kd, r.kd_max, 1e-12);
    EXPECT_NEAR(d.t_ff, r.t_max, 1e-12);
    // All-ones on the wire.
    EXPECT_EQ(f.data[0], 0xFF);
    EXPECT_EQ(f.data[7], 0xFF);

    const MitCommand low{-1e9, -1e9, -1.0, -1.0, -1e9};
    result = packCommand(1, low, r, f);
    EXPECT_EQ(result.clamped,
              kClampedPosition | kClampedVelocity | kClampedKp | kClampedKd | kClampedTorque);
    ASSERT_EQ(unpackCommand(f, r, d), CodecError::kNone);
    EXPECT_DOUBLE_EQ(d.p_des, r.p_min);
    EXPECT_DOUBLE_EQ(d.v_des, r.v_min);
    EXPECT_DOUBLE_EQ(d.kp, 0.0);
    EXPECT_DOUBLE_EQ(d.kd, 0.0);
    EXPECT_DOUBLE_EQ(d.t_ff, r.t_min);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], 0x00);

    // Exactly at the limits: not reported as clamped.
    const MitCommand at{r.p_max, r.v_min, r.kp_max, r.kd_min, r.t_max};
    EXPECT_EQ(packCommand(1, at, r, f).clamped, kClampedNone);
  }
}

// Only the two end codes of the velocity field are a clamped ("at least this fast") reading; every other code,
// including the one just inside, is an ordinary value.
TEST(MitProtocol, AVelocityAtEitherFullScaleCodeIsFlaggedSaturated) {
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  const struct {
    std::uint32_t code;
    bool saturated;
  } cases[] = {{0, true}, {1, false}, {2048, false}, {4094, false}, {4095, true}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.code);
    CanFrame frame;
    frame.id = 0;
    frame.dlc = 6;
    frame.data = {2, 0x80, 0x00, static_cast<std::uint8_t>(c.code >> 4), static_cast<std::uint8_t>((c.code & 0xF) << 4 | 0x8),
                  0x00, 0, 0};
    MitReply reply;
    ASSERT_EQ(unpackReply(frame, r, reply), CodecError::kNone);
    EXPECT_EQ(reply.velocity_saturated, c.saturated);
    if (c.saturated) {
      EXPECT_NEAR(std::abs(reply.velocity), r.v_max, 1e-9);
    }
  }
}

TEST(MitProtocol, ZeroTorqueCommandHasZeroGainsAndNearZeroTorque) {
  for (MotorType type : kAllTypes) {
    const MitRanges& r = mitRanges(type);
    CanFrame f;
    ASSERT_TRUE(packZeroTorqueCommand(4, r, f).ok());
    MitCommand d;
    ASSERT_EQ(unpackCommand(f, r, d), CodecError::kNone);
    EXPECT_EQ(d.kp, 0.0);
    EXPECT_EQ(d.kd, 0.0);
    EXPECT_LE(std::abs(d.t_ff), halfStep(r.t_min, r.t_max, 12));
  }
}

TEST(MitProtocol, NonFiniteCommandsAndBadIdsAreRejectedWithAReason) {
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  CanFrame f;
  MitCommand c;
  c.kp = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(packCommand(1, c, r, f).error, CodecError::kNonFinite);
  c.kp = 0.0;
  c.t_ff = std::numeric_limits<double>::infinity();
  EXPECT_EQ(packCommand(1, c, r, f).error, CodecError::kNonFinite);
  c.t_ff = 0.0;
  EXPECT_EQ(packCommand(0, c, r, f).error, CodecError::kOutOfRange);
  EXPECT_EQ(packCommand(256, c, r, f).error, CodecError::kOutOfRange);
  EXPECT_EQ(packCommand(0x800, c, r, f).error, CodecError::kOutOfRange);
  EXPECT_EQ(packSpecial(0, SpecialCommand::kEnterMotorMode, f), CodecError::kOutOfRange);
  EXPECT_EQ(packSpecial(1, SpecialCommand::kNone, f), CodecError::kOutOfRange);
  MitReply reply;
  reply.motor_id = 0;
  EXPECT_EQ(packReply(reply, r, f), CodecError::kOutOfRange);
  reply.motor_id = 1;
  reply.velocity = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(packReply(reply, r, f), CodecError::kNonFinite);
  EXPECT_STRNE(toString(CodecError::kNonFinite), toString(CodecError::kOutOfRange));
}

TEST(MitProtocol, SpecialFramesHaveTheDataSheetBytes) {
  const struct {
    SpecialCommand command;
    std::uint8_t last;
  } cases[] = {{SpecialCommand::kEnterMotorMode, 0xFC},
               {SpecialCommand::kExitMotorMode, 0xFD},
               {SpecialCommand::kSetZero, 0xFE}};
  for (const auto& c : cases) {
    CanFrame f;
    ASSERT_EQ(packSpecial(9, c.command, f), CodecError::kNone);
    EXPECT_EQ(f.id, 9);
    EXPECT_EQ(f.dlc, 8);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], 0xFF);
    EXPECT_EQ(f.data[7], c.last);
    EXPECT_EQ(classifySpecial(f), c.command);
    MitCommand d;
    EXPECT_EQ(unpackCommand(f, mitRanges(MotorType::kAk80_9), d), CodecError::kSpecialFrame);
  }
  // 0xFF x7 followed by anything else is an ordinary (saturated) command, not a special frame.
  CanFrame f;
  ASSERT_EQ(packSpecial(9, SpecialCommand::kEnterMotorMode, f), CodecError::kNone);
  f.data[7] = 0xFB;
  EXPECT_EQ(classifySpecial(f), SpecialCommand::kNone);
  f.data[7] = 0xFC;
  f.dlc = 7;
  EXPECT_EQ(classifySpecial(f), SpecialCommand::kNone);
}

TEST(MitProtocol, MalformedFramesAreRejectedWithAReason) {
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  MitReply reply;
  reply.motor_id = 5;
  CanFrame f;
  ASSERT_EQ(packReply(reply, r, f), CodecError::kNone);
  MitReply d;
  for (std::uint8_t dlc : {0, 1, 5, 7}) {
    CanFrame bad = f;
    bad.dlc = dlc;
    EXPECT_EQ(unpackReply(bad, r, d), CodecError::kWrongLength) << int{dlc};
  }
  EXPECT_EQ(unpackReplyFrom(f, 6, r, d), CodecError::kUnknownId);
  CanFrame no_id = f;
  no_id.data[0] = 0;
  EXPECT_EQ(unpackReply(no_id, r, d), CodecError::kUnknownId);

  MitCommand c;
  CanFrame cmd;
  ASSERT_TRUE(packCommand(2, c, r, cmd).ok());
  cmd.dlc = 6;
  EXPECT_EQ(unpackCommand(cmd, r, c), CodecError::kWrongLength);
}

TEST(MitProtocol, RandomBytesAlwaysGiveAStatusAndInRangeValues) {
  std::mt19937_64 rng(kSeed + 2);
  SCOPED_TRACE(testing::Message() << "seed " << kSeed + 2);
  std::uniform_int_distribution<int> byte(0, 255), dlc(0, 8);
  for (MotorType type : kAllTypes) {
    const MitRanges& r = mitRanges(type);
    for (int i = 0; i < 20000; ++i) {
      CanFrame f;
      f.id = static_cast<std::uint16_t>(byte(rng));
      f.dlc = static_cast<std::uint8_t>(dlc(rng));
      for (auto& b : f.data) b = static_cast<std::uint8_t>(byte(rng));
      MitReply reply;
      if (unpackReply(f, r, reply) == CodecError::kNone) {
        EXPECT_TRUE(f.dlc == 6 || f.dlc == 8);
        EXPECT_GE(reply.position, r.p_min);
        EXPECT_LE(reply.position, r.p_max);
        EXPECT_GE(reply.velocity, r.v_min);
        EXPECT_LE(reply.velocity, r.v_max);
        EXPECT_GE(reply.torque, r.t_min);
        EXPECT_LE(reply.torque, r.t_max + 1e-12);
      }
      MitCommand command;
      if (unpackCommand(f, r, command) == CodecError::kNone) {
        EXPECT_EQ(f.dlc, 8);
        EXPECT_GE(command.kp, 0.0);
        EXPECT_LE(command.kd, r.kd_max + 1e-12);
      }
      static_cast<void>(classifySpecial(f));
    }
  }
}

TEST(MitProtocol, CodecAllocatesNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  CanFrame f;
  MitCommand c{1.0, 2.0, 3.0, 0.5, -1.0};
  MitReply reply;
  reply.motor_id = 1;
  double sink = 0.0;
  rmpwbc::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    c.p_des = 0.001 * i;
    static_cast<void>(packCommand(1, c, r, f));
    static_cast<void>(unpackCommand(f, r, c));
    static_cast<void>(packReply(reply, r, f));
    static_cast<void>(unpackReply(f, r, reply));
    static_cast<void>(packSpecial(1, SpecialCommand::kEnterMotorMode, f));
    sink += reply.position + c.kp;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
