#include "firmware/safety/safety_supervisor.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "test/support/allocation_counter.hpp"

namespace rmpwbc::safety {
namespace {

constexpr int kJoints = 6;
constexpr int kFeet = 2;
using Supervisor = SafetySupervisor<kJoints, kFeet>;

struct Fixture {
  io::SensorFrame<kJoints> sensors;
  SafetyInputs<kFeet> inputs;
  io::CommandFrame<kJoints> command;
  Fixture() {
    inputs.base_height = 0.45;
    inputs.foot_should_be_in_contact = {true, true};
    inputs.foot_height = {0.0, 0.0};
    for (auto& c : command.joints) c = io::JointCommand{0.3, 0.0, 5.0, 1.5, 2.0, true};
  }
  void tick(Supervisor& s, double t) {
    sensors.timestamp_ns = static_cast<std::int64_t>(t * 1e9);
    s.update(sensors, inputs, command);
  }
};

TEST(SafetySupervisor, PassesCommandsThroughWhileHealthy) {
  Supervisor s;
  Fixture f;
  f.tick(s, 0.0);
  EXPECT_EQ(s.status().state, SafetyState::kRunning);
  EXPECT_DOUBLE_EQ(f.command.joints[0].tau_ff, 2.0);
  EXPECT_TRUE(f.command.joints[0].enable);
}

struct FaultCase {
  const char* name;
  void (*inject)(Fixture&);
  FaultReason expected;
};

TEST(SafetySupervisor, EachFaultTripsWithItsReasonThenDampsThenSwitchesOff) {
  const FaultCase cases[] = {
      {"low base", [](Fixture& f) { f.inputs.base_height = 0.2; }, FaultReason::kBaseTooLow},
      {"nan base", [](Fixture& f) { f.inputs.base_height = std::numeric_limits<double>::quiet_NaN(); },
       FaultReason::kBaseTooLow},
      {"roll", [](Fixture& f) { f.inputs.roll = -0.9; }, FaultReason::kTiltTooLarge},
      {"pitch", [](Fixture& f) { f.inputs.pitch = 0.9; }, FaultReason::kTiltTooLarge},
      {"stance foot", [](Fixture& f) { f.inputs.foot_height[1] = 0.15; }, FaultReason::kStanceFootLifted},
      {"nan command", [](Fixture& f) { f.command.joints[3].tau_ff = std::numeric_limits<double>::infinity(); },
       FaultReason::kNonFiniteCommand},
      {"velocity", [](Fixture& f) { f.sensors.joint_velocity[2] = 100.0; }, FaultReason::kJointVelocityLimit},
      {"stop", [](Fixture& f) { f.inputs.stop_requested = true; }, FaultReason::kExternalStop},
      {"estimate nan", [](Fixture& f) { f.inputs.estimate_finite = false; }, FaultReason::kEstimatorDivergence},
      {"estimate speed", [](Fixture& f) { f.inputs.base_speed = 3.5; }, FaultReason::kEstimatorDivergence},
      {"estimate speed nan", [](Fixture& f) { f.inputs.base_speed = std::numeric_limits<double>::quiet_NaN(); },
       FaultReason::kEstimatorDivergence},
      {"joint above range", [](Fixture& f) { f.sensors.joint_position[2] = 2.0 + 0.051; },
       FaultReason::kJointPositionLimit},
      {"joint below range", [](Fixture& f) { f.sensors.joint_position[4] = -1.0 - 0.051; },
       FaultReason::kJointPositionLimit},
  };
  for (const FaultCase& c : cases) {
    SCOPED_TRACE(c.name);
    Supervisor s;
    s.setJointVelocityLimits({30, 30, 30, 30, 30, 30});
    s.setJointPositionLimits({-1, -1, -1, -1, -1, -1}, {2, 2, 2, 2, 2, 2});
    Fixture f;
    f.sensors.joint_position.setConstant(2.0 + 0.049);  // inside the margin: no fault
    f.tick(s, 1.0);
    ASSERT_EQ(s.status().state, SafetyState::kRunning);
    f.sensors.joint_position.setZero();
    c.inject(f);
    f.tick(s, 1.002);
    EXPECT_EQ(s.status().state, SafetyState::kDamping);
    EXPECT_EQ(s.status().reason, c.expected);
    for (const auto& j : f.command.joints) {
      EXPECT_TRUE(j.enable);
      EXPECT_EQ(j.kp, 0.0);
      EXPECT_EQ(j.tau_ff, 0.0);
      EXPECT_EQ(j.kd, s.limits().damping_kd);
    }
    // Latched: healthy inputs do not bring it back.
    Fixture healthy;
    healthy.tick(s, 1.004);
    EXPECT_EQ(s.status().state, SafetyState::kDamping);
    healthy.tick(s, 1.002 + s.limits().damping_duration + 1e-6);
    EXPECT_EQ(s.status().state, SafetyState::kOff);
    for (const auto& j : healthy.command.joints) {
      EXPECT_FALSE(j.enable);
      EXPECT_EQ(j.kd, 0.0);
    }
    s.reset();
    healthy = Fixture{};
    healthy.tick(s, 5.0);
    EXPECT_EQ(s.status().state, SafetyState::kRunning);
  }
}

TEST(SafetySupervisor, ToleratesBriefSensorAndControllerFaults) {
  Supervisor s;
  Fixture f;
  f.sensors.fault_flags = io::kFaultImuStale;
  for (int i = 0; i < s.limits().max_sensor_fault_ticks; ++i) f.tick(s, 0.002 * i);
  EXPECT_EQ(s.status().state, SafetyState::kRunning);
  f.tick(s, 1.0);
  EXPECT_EQ(s.status().reason, FaultReason::kSensorFault);

  Supervisor s2;
  Fixture g;
  g.inputs.controller_ok = false;
  for (int i = 0; i < s2.limits().max_controller_fault_ticks; ++i) g.tick(s2, 0.002 * i);
  EXPECT_EQ(s2.status().state, SafetyState::kRunning);
  g.inputs.controller_ok = true;  // a good tick resets the count
  g.tick(s2, 0.5);
  g.inputs.controller_ok = false;
  for (int i = 0; i < s2.limits().max_controller_fault_ticks; ++i) g.tick(s2, 0.6 + 0.002 * i);
  EXPECT_EQ(s2.status().state, SafetyState::kRunning);
  g.tick(s2, 1.0);
  EXPECT_EQ(s2.status().reason, FaultReason::kControllerFault);
}

// New sensor bits (frozen IMU, non-finite joints, a saturated velocity the position does not follow) count as
// sensor faults like the old ones; a saturated velocity alone does not.
TEST(SafetySupervisor, FrozenImuAndInvalidJointsAreSensorFaults) {
  for (std::uint32_t bit : {static_cast<std::uint32_t>(io::kFaultImuFrozen), static_cast<std::uint32_t>(io::kFaultJointInvalid),
                            static_cast<std::uint32_t>(io::kFaultJointVelocityImplausible)}) {
    Supervisor s;
    Fixture f;
    f.sensors.fault_flags = bit;
    for (int i = 0; i <= s.limits().max_sensor_fault_ticks; ++i) f.tick(s, 0.002 * i);
    EXPECT_EQ(s.status().reason, FaultReason::kSensorFault) << bit;
    EXPECT_EQ(s.status().sensor_flags & bit, bit);
  }
  // Mocap loss alone never stops the robot: the controller walks on its own estimate; nor does a velocity at the
  // reply's full scale (the joint is at least that fast: what follows is judged by the sensor monitor).
  Supervisor s;
  Fixture f;
  f.sensors.fault_flags = io::kFaultMocapStale | io::kFaultMocapInvalid | io::kFaultJointVelocitySaturated;
  for (int i = 0; i < 100; ++i) f.tick(s, 0.002 * i);
  EXPECT_EQ(s.status().state, SafetyState::kRunning);
}

// Saturation is tolerated for max_saturation_ticks (touchdown peaks), a fault when it lasts longer.
TEST(SafetySupervisor, SustainedTorqueSaturationTrips) {
  Supervisor s;
  s.setJointEffortLimits({10, 10, 10, 10, 10, 10});
  Fixture f;
  const int n = s.limits().max_saturation_ticks;
  f.sensors.joint_torque[1] = -9.9;  // 99 % of the limit
  for (int i = 0; i < n; ++i) f.tick(s, 0.002 * i);
  EXPECT_EQ(s.status().state, SafetyState::kRunning);
  f.sensors.joint_torque[1] = 9.7;  // below 98 %: the count restarts
  f.tick(s, 0.002 * n);
  EXPECT_EQ(s.status().saturation_ticks, 0);
  f.sensors.joint_torque[1] = 10.0;
  for (int i = 0; i <= n; ++i) f.tick(s, 1.0 + 0.002 * i);
  EXPECT_EQ(s.status().reason, FaultReason::kTorqueSaturation);
}

TEST(SafetySupervisor, SwingFootMayBeHigh) {
  Supervisor s;
  Fixture f;
  f.inputs.foot_should_be_in_contact = {true, false};
  f.inputs.foot_height = {0.0, 0.3};
  f.tick(s, 0.0);
  EXPECT_EQ(s.status().state, SafetyState::kRunning);
}

TEST(SafetySupervisor, UpdateAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable under sanitizers";
  Supervisor s;
  Fixture f;
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) f.tick(s, 0.002 * i);
  f.inputs.base_height = 0.0;
  for (int i = 100; i < 200; ++i) f.tick(s, 0.002 * i);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace rmpwbc::safety
