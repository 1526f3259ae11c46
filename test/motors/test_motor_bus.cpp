// The MotorBus driver against the emulated motors over the in-process bus: lifecycle, joint-side read/write
// through Pat's mapping, the remembered-command guard, stale and faulted joints, bus failure and recovery, and
// no allocation on read/write.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/can/in_process_bus.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "hal/motor/motor_bus.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "test/support/allocation_counter.hpp"
#include "test/support/emulated_pat_motors.hpp"

namespace {

using namespace rmpwbc::hal::motor;
using rmpwbc::hal::can::CanFrame;
using rmpwbc::hal::can::InProcessBus;
using rmpwbc::sim::motors::EmulatedMotorSet;
using rmpwbc::sim::motors::EmulatedMotorSettings;
namespace io = rmpwbc::io;

constexpr int kJoints = kPatJointCount;
using Vector6 = Eigen::Matrix<double, kJoints, 1>;

// Pat's bus: the driver on the wire to the emulated motors (test/support/emulated_pat_motors.hpp).
struct PatBus : rmpwbc::test::EmulatedPatMotors {
  explicit PatBus(EmulatedMotorSettings settings = {})
      : EmulatedPatMotors(settings), driver(bus.host(), patJointMapping()) {}

  MotorBus<kJoints> driver;
  io::SensorFrame<kJoints> sensors;
  io::CommandFrame<kJoints> commands;
};

// Joint-side resolution of a motor reading: the motor's quantization step divided by the belt.
double positionTolerance(int j) {
  const auto map = patJointMapping()[static_cast<std::size_t>(j)];
  const MitRanges& r = mitRanges(map.type);
  return quantizationStep(r.p_min, r.p_max, kPositionBits) / map.ratio;
}

TEST(MotorBus, LifecycleRefusesCallsOutOfOrder) {
  PatBus pat;
  EXPECT_EQ(pat.driver.state(), MotorBusState::kUnconfigured);
  EXPECT_EQ(pat.driver.activate(), MotorBusStatus::kWrongState);
  EXPECT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kWrongState);
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kWrongState);
  EXPECT_TRUE(pat.sensors.fault_flags & io::kFaultJointStale);
  EXPECT_EQ(pat.bus.pendingToDevice(), 0u);  // nothing was sent

  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  EXPECT_EQ(pat.driver.state(), MotorBusState::kInactive);
  EXPECT_EQ(pat.driver.deactivate(), MotorBusStatus::kWrongState);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  EXPECT_EQ(pat.driver.state(), MotorBusState::kActive);
  EXPECT_EQ(pat.driver.configure(), MotorBusStatus::kWrongState);
  EXPECT_EQ(pat.driver.setZero(0), MotorBusStatus::kWrongState);
  ASSERT_EQ(pat.driver.deactivate(), MotorBusStatus::kOk);
  EXPECT_EQ(pat.driver.state(), MotorBusState::kInactive);
}

TEST(MotorBus, ConfigureRejectsABadMappingAndNamesTheJoint) {
  InProcessBus bus;
  auto mapping = patJointMapping();
  mapping[3].motor_id = mapping[0].motor_id;
  MotorBus<kJoints> driver(bus.host(), mapping);
  EXPECT_EQ(driver.configure(), MotorBusStatus::kConfigError);
  EXPECT_EQ(driver.mappingError(), MappingError::kDuplicateId);
  EXPECT_EQ(driver.badJoint(), 3);
  EXPECT_EQ(driver.state(), MotorBusState::kUnconfigured);
}

TEST(MotorBus, ActivateEntersMotorModeAndOverridesTheRememberedCommand) {
  PatBus pat;
  // A motor left in a dangerous state by a previous session: high gains towards a far position, then disabled.
  CanFrame f;
  auto& hip = pat.motors.motor(1);
  ASSERT_EQ(packSpecial(2, SpecialCommand::kEnterMotorMode, f), CodecError::kNone);
  hip.handleFrame(f);
  ASSERT_TRUE(packCommand(2, {3.0, 0.0, 200.0, 2.0, 0.0}, mitRanges(MotorType::kAk80_9), f).ok());
  hip.handleFrame(f);
  ASSERT_EQ(packSpecial(2, SpecialCommand::kExitMotorMode, f), CodecError::kNone);
  hip.handleFrame(f);
  ASSERT_EQ(hip.lastCommand().kp, 200.0);

  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_TRUE(pat.motors.motor(j).motorMode()) << j;
    EXPECT_EQ(pat.motors.motor(j).lastCommand().kp, 0.0) << j;
    EXPECT_EQ(pat.motors.motor(j).lastCommand().kd, 0.0) << j;
    EXPECT_LT(std::abs(pat.tau[j]), 0.01) << j;  // no torque beyond the protocol's half-step floor
  }
}

TEST(MotorBus, ReadGivesJointSideStateThroughTheMapping) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.qd << 0.5, -1.0, 2.0, -0.5, 1.0, -2.0;
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.sensors.fault_flags, io::kFaultNone);
  for (int j = 0; j < kJoints; ++j) {
    const auto map = patJointMapping()[static_cast<std::size_t>(j)];
    const MitRanges& r = mitRanges(map.type);
    EXPECT_NEAR(pat.sensors.joint_position[j], pat.q[j], positionTolerance(j)) << j;
    EXPECT_NEAR(pat.sensors.joint_velocity[j], pat.qd[j],
                quantizationStep(r.v_min, r.v_max, kVelocityBits) / map.ratio) << j;
    EXPECT_EQ(pat.sensors.joint_fault[j], 0u);
    EXPECT_TRUE(pat.driver.hasReply(j));
  }
  // Two replies per motor arrived (enter + zero torque); the driver drained both in one read.
  EXPECT_EQ(pat.driver.diagnostics().replies_received, 12u);
  EXPECT_EQ(pat.bus.pendingToHost(), 0u);
}

TEST(MotorBus, WriteSendsEachJointCommandOnItsMotorsOutputSide) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);

  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int round = 0; round < 50; ++round) {
    for (int j = 0; j < kJoints; ++j) {
      auto& c = pat.commands.joints[static_cast<std::size_t>(j)];
      c.q_des = 0.5 * u(rng);
      c.qd_des = u(rng);
      c.kp = 5.0 + 3.0 * u(rng);
      c.kd = 1.5 + 0.5 * u(rng);
      c.tau_ff = 2.0 * u(rng);
      c.enable = true;
    }
    ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);
    pat.exchange();
    ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
    for (int j = 0; j < kJoints; ++j) {
      const auto map = patJointMapping()[static_cast<std::size_t>(j)];
      const MitRanges& r = mitRanges(map.type);
      const auto& c = pat.commands.joints[static_cast<std::size_t>(j)];
      const MitCommand& got = pat.motors.motor(j).lastCommand();
      EXPECT_NEAR(got.p_des, motorPositionFromJoint(map, c.q_des), quantizationStep(r.p_min, r.p_max, 16));
      EXPECT_NEAR(got.v_des, motorVelocityFromJoint(map, c.qd_des), quantizationStep(r.v_min, r.v_max, 12));
      EXPECT_NEAR(got.kp, c.kp / (map.ratio * map.ratio), quantizationStep(r.kp_min, r.kp_max, 12));
      EXPECT_NEAR(got.kd, c.kd / (map.ratio * map.ratio), quantizationStep(r.kd_min, r.kd_max, 12));
      EXPECT_NEAR(got.t_ff, motorTorqueFromJoint(map, c.tau_ff), quantizationStep(r.t_min, r.t_max, 12));
      // The joint torque the simulator applies is the joint-side PD law of the decoded command, friction
      // included (the quantization of the command itself is bounded just above).
      const double r2 = map.ratio * map.ratio;
      const double friction = 0.01 * pat.qd[j] + 0.2 * std::tanh(pat.qd[j] / 0.05);
      const double law = got.kp * r2 * (jointPositionFromMotor(map, got.p_des) - pat.q[j]) +
                         got.kd * r2 * (jointVelocityFromMotor(map, got.v_des) - pat.qd[j]) +
                         jointTorqueFromMotor(map, got.t_ff) - friction;
      EXPECT_NEAR(pat.tau[j], law, 1e-9) << "joint " << j;
    }
  }
}

TEST(MotorBus, DisabledAndNonFiniteJointsGetZeroTorque) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  for (auto& c : pat.commands.joints) c = {0.0, 0.0, 50.0, 1.0, 1.0, true};
  pat.commands.joints[1].enable = false;
  pat.commands.joints[4].kp = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kBadCommand);
  pat.exchange();
  EXPECT_EQ(pat.motors.motor(1).lastCommand().kp, 0.0);
  EXPECT_EQ(pat.motors.motor(4).lastCommand().kp, 0.0);
  EXPECT_GT(pat.motors.motor(0).lastCommand().kp, 0.0);
  EXPECT_EQ(pat.driver.diagnostics().rejected_commands, 1u);
  EXPECT_EQ(pat.driver.diagnostics().last_codec_error, CodecError::kNonFinite);
}

TEST(MotorBus, AMotorThatDoesNotAnswerIsMarkedStaleAndKeepsItsLastValue) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  const double knee_before = pat.sensors.joint_position[2];

  pat.motors.motor(2).setResponding(false);
  for (int tick = 1; tick <= 3; ++tick) {
    pat.q[2] += 0.1;  // the knee moves but nobody says so
    ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);
    pat.exchange();
    EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kStale);
    EXPECT_EQ(pat.sensors.joint_fault[2], io::kFaultJointStale);
    EXPECT_TRUE(pat.sensors.fault_flags & io::kFaultJointStale);
    EXPECT_EQ(pat.sensors.joint_position[2], knee_before);
    EXPECT_EQ(pat.driver.diagnostics().consecutive_stale[2], static_cast<std::uint32_t>(tick));
    for (int j : {0, 1, 3, 4, 5}) EXPECT_EQ(pat.sensors.joint_fault[j], 0u) << j;
  }
  pat.motors.motor(2).setResponding(true);
  ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);
  pat.exchange();
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.sensors.fault_flags & io::kFaultJointStale, 0u);
  EXPECT_NEAR(pat.sensors.joint_position[2], pat.q[2], positionTolerance(2));
  EXPECT_EQ(pat.driver.diagnostics().stale_joint_reads, 3u);
}

TEST(MotorBus, ReadLeavesOtherFaultFlagsAlone) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  pat.sensors.fault_flags = io::kFaultImuStale | io::kFaultJointStale;
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.sensors.fault_flags, static_cast<std::uint32_t>(io::kFaultImuStale));
}

TEST(MotorBus, AReportedErrorCodeFlagsTheJoint) {
  EmulatedMotorSettings settings;
  settings.reply_with_status = true;
  PatBus pat(settings);
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.motors.motor(5).setErrorCode(1);
  pat.exchange();
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kMotorFault);
  EXPECT_EQ(pat.sensors.joint_fault[5], io::kFaultJointReported);
  EXPECT_TRUE(pat.sensors.fault_flags & io::kFaultJointReported);
  EXPECT_EQ(pat.driver.diagnostics().error_code[5], 1);
  EXPECT_EQ(pat.driver.diagnostics().temperature[5], settings.temperature);
}

// A reply whose velocity field sits at its full-scale code (either end) is a clamped reading: the joint is
// flagged (recorded, not a stop: docs/faults-and-bad-input.md) and the motor's counter grows; the next
// ordinary reply clears the flag.
TEST(MotorBus, AVelocityAtFullScaleFlagsTheJoint) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.sensors.fault_flags & io::kFaultJointVelocitySaturated, 0u);
  for (const double motor_velocity : {1e3, -1e3}) {  // clamped to +v_max / -v_max by packReply: codes 0xFFF / 0
    SCOPED_TRACE(motor_velocity);
    ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);  // every motor answers its command
    pat.exchange();
    const JointMotorMap m = patJointMapping()[0];
    MitReply reply;
    reply.motor_id = static_cast<std::uint8_t>(m.motor_id);
    reply.position = 0.1;
    reply.velocity = motor_velocity;
    CanFrame frame;
    ASSERT_EQ(packReply(reply, mitRanges(m.type), frame), CodecError::kNone);
    ASSERT_TRUE(pat.bus.device().send(frame) == rmpwbc::hal::can::CanStatus::kOk);  // after the motor's own reply
    ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
    EXPECT_EQ(pat.sensors.joint_fault[0] & io::kFaultJointVelocitySaturated, io::kFaultJointVelocitySaturated);
    EXPECT_EQ(pat.sensors.fault_flags & io::kFaultJointVelocitySaturated, io::kFaultJointVelocitySaturated);
    EXPECT_EQ(pat.sensors.joint_fault[1] & io::kFaultJointVelocitySaturated, 0u);
    EXPECT_NEAR(std::abs(pat.sensors.joint_velocity[0]), 50.0, 1e-9);  // AK60-6 v_max, ratio 1 at the output
  }
  EXPECT_EQ(pat.driver.diagnostics().velocity_saturated[0], 2u);
  ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.sensors.fault_flags & io::kFaultJointVelocitySaturated, 0u);
}

TEST(MotorBus, ForeignAndMalformedFramesAreCountedAndIgnored) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  MitReply foreign;
  foreign.motor_id = 42;
  CanFrame f;
  ASSERT_EQ(packReply(foreign, mitRanges(MotorType::kAk80_9), f), CodecError::kNone);
  ASSERT_EQ(pat.bus.device().send(f), rmpwbc::hal::can::CanStatus::kOk);
  f.dlc = 3;
  ASSERT_EQ(pat.bus.device().send(f), rmpwbc::hal::can::CanStatus::kOk);
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
  EXPECT_EQ(pat.driver.diagnostics().unknown_id_frames, 1u);
  EXPECT_EQ(pat.driver.diagnostics().malformed_frames, 1u);
}

TEST(MotorBus, AReplyIdFilterIgnoresFramesOnOtherIds) {
  InProcessBus bus;
  MotorBusSettings settings;
  settings.reply_can_id = kHostId;
  MotorBus<kJoints> driver(bus.host(), patJointMapping(), settings);
  EmulatedMotorSet<kJoints> motors(bus.device(), patJointMapping());
  ASSERT_EQ(driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(driver.activate(), MotorBusStatus::kOk);
  motors.service();
  // Another node's 8-byte frame whose first byte happens to be one of our motor ids.
  CanFrame other;
  other.id = 0x123;
  other.dlc = 8;
  other.data[0] = 2;
  ASSERT_EQ(bus.device().send(other), rmpwbc::hal::can::CanStatus::kOk);
  io::SensorFrame<kJoints> sensors;
  EXPECT_EQ(driver.read(sensors), MotorBusStatus::kOk);
  EXPECT_EQ(driver.diagnostics().unknown_id_frames, 1u);
  EXPECT_EQ(driver.diagnostics().replies_received, 12u);
}

TEST(MotorBus, ABusFailureFaultsTheDriverAndRecoveryStopsTheMotors) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);

  pat.bus.setBusOff(true);
  EXPECT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kBusError);
  EXPECT_EQ(pat.driver.state(), MotorBusState::kFault);
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kBusError);
  EXPECT_TRUE(pat.sensors.fault_flags & io::kFaultBusError);
  EXPECT_EQ(pat.driver.recover(), MotorBusStatus::kBusError);  // still off: stays in fault
  EXPECT_EQ(pat.driver.state(), MotorBusState::kFault);
  EXPECT_EQ(pat.driver.activate(), MotorBusStatus::kWrongState);

  pat.bus.setBusOff(false);
  pat.bus.clear();
  ASSERT_EQ(pat.driver.recover(), MotorBusStatus::kOk);
  EXPECT_EQ(pat.driver.state(), MotorBusState::kInactive);
  pat.exchange();
  for (int j = 0; j < kJoints; ++j) EXPECT_FALSE(pat.motors.motor(j).motorMode()) << j;
  // And it can come back.
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  pat.exchange();
  EXPECT_EQ(pat.driver.read(pat.sensors), MotorBusStatus::kOk);
}

TEST(MotorBus, DeactivateSendsZeroTorqueThenExitsMotorMode) {
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  for (auto& c : pat.commands.joints) c = {0.0, 0.0, 20.0, 1.0, 0.0, true};
  ASSERT_EQ(pat.driver.write(pat.commands), MotorBusStatus::kOk);
  pat.exchange();
  ASSERT_EQ(pat.driver.deactivate(), MotorBusStatus::kOk);
  pat.exchange();
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_FALSE(pat.motors.motor(j).motorMode()) << j;
    // Remembered for the next enable is the zero-torque command, not the 20 N m/rad one.
    EXPECT_EQ(pat.motors.motor(j).lastCommand().kp, 0.0) << j;
  }
}

TEST(MotorBus, ReadAndWriteAllocateNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  PatBus pat;
  ASSERT_EQ(pat.driver.configure(), MotorBusStatus::kOk);
  ASSERT_EQ(pat.driver.activate(), MotorBusStatus::kOk);
  for (auto& c : pat.commands.joints) c = {0.1, 0.0, 5.0, 1.5, 0.2, true};
  std::size_t allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    rmpwbc::test::AllocationScope scope;
    for (int tick = 0; tick < 500; ++tick) {
      pat.exchange();
      static_cast<void>(pat.driver.read(pat.sensors));
      static_cast<void>(pat.driver.write(pat.commands));
    }
    allocations = scope.allocations();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
