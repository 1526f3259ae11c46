// Fault injection in Pat's closed loop (issue 18, item 3): every fault class of the fault table (docs/faults-and-bad-input.md) gets its
// defined reaction. Stops: detected within the supervisor's tolerance, with the expected reason, in the log, the
// motors left without stiffness or torque (damping, then off after the damping time); degrading faults (mocap,
// corrupt frames): no stop, no fall, and the fault is visible in the sensor flags.
#include <gtest/gtest.h>

#include <string>

#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/gait/gait_scheduler.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "sim_host/experiments/faults/pat_fault_injection.hpp"

namespace rmpwbc::sim {
namespace {

class FaultInjection : public ::testing::TestWithParam<FaultClassInfo> {};

TEST_P(FaultInjection, GetsItsDefinedReaction) {
  const FaultClassInfo info = GetParam();
  FaultRunOptions o;  // seed 1, fault a quarter into the second left swing, 3 s observed
  const FaultRunResult r = runFaultScenario(info.fault, o);
  SCOPED_TRACE(info.name);
  if (info.must_stop) {
    ASSERT_TRUE(r.detected) << "no safety stop";
    EXPECT_EQ(r.reason, info.expected_reason) << safety::toString(r.reason);
    // Sensor faults are tolerated for 5 ticks (10 ms), then stop.
    EXPECT_GE(r.detection_delay, 0.0);
    EXPECT_LE(r.detection_delay, 0.25) << "s";
    if (info.expected_reason == safety::FaultReason::kSensorFault) {
      EXPECT_LE(r.detection_delay, 0.032) << "s";  // frozen: 10 identical samples, then 5 tolerated ticks
    }
    EXPECT_TRUE(r.logged);
    EXPECT_TRUE(r.motors_safe);
    EXPECT_EQ(r.final_state, safety::SafetyState::kOff) << "3 s after the fault: damping (2 s) is over";
  } else {
    EXPECT_FALSE(r.detected) << "stopped by " << safety::toString(r.reason) << " after " << r.detection_delay << " s";
    EXPECT_FALSE(r.fell) << "fell at " << r.fall_time << " s";
    if (info.fault == FaultClass::kMocapLost) {
      EXPECT_NE(r.sensor_flags & io::kFaultMocapStale, 0u);
    }
    if (info.fault == FaultClass::kLateReplies) {
      EXPECT_NE(r.sensor_flags & io::kFaultJointStale, 0u) << "the held-back ticks are seen as stale";
    }
    if (info.fault == FaultClass::kNanMocap) {
      EXPECT_NE(r.sensor_flags & io::kFaultMocapInvalid, 0u);
    }
  }
  EXPECT_TRUE(r.asDefined());
}

INSTANTIATE_TEST_SUITE_P(EveryFaultClass, FaultInjection, ::testing::ValuesIn(faultClasses()),
                         [](const ::testing::TestParamInfo<FaultClassInfo>& param_info) {
                           std::string n;
                           for (const char* c = param_info.param.name; *c != '\0'; ++c) n += *c == '-' ? '_' : *c;
                           return n;
                         });

// The default injection time falls in the left foot's swing of the shipped gait schedule: the phase the rows'
// expected reasons hold for (with the left leg loaded some faults stop first under another reason).
TEST(FaultInjectionSchedule, DefaultInjectionIsAQuarterIntoALeftSwing) {
  const control::LocomotionConfig config =
      control::loadLocomotionConfig(std::string(RMPWBC_SOURCE_DIR) + "/sim_host/config/pat.cfg");
  const double t = leftSwingInjectionTime(config);
  gait::GaitScheduler gait;
  ASSERT_EQ(gait.setParameters(config.gait), gait::ConfigError::kNone);
  gait.update(kFaultRunStepCommandTime, {gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
  const gait::GaitState& s = gait.update(t, {});
  EXPECT_EQ(s.phase, gait::PhaseKind::kSwing) << gait::toString(s.phase) << " at " << t << " s";
  EXPECT_EQ(s.phase_foot, gait::Foot::kLeft);
  EXPECT_FALSE(s.feet[static_cast<std::size_t>(gait::index(gait::Foot::kLeft))].in_contact);
  EXPECT_NEAR(s.phase_progress, 0.25, 1e-6);
}

// Without a fault the same run is not stopped (the detections do not fire on a healthy robot).
TEST(FaultInjectionBaseline, AHealthyRunIsNotStopped) {
  FaultRunOptions o;
  o.inject_at = 4.9;  // a fault that begins after the observed window ends is never seen
  o.observe_for = 0.0;
  const FaultRunResult r = runFaultScenario(FaultClass::kImuSilent, o);
  EXPECT_FALSE(r.detected) << safety::toString(r.reason);
  EXPECT_FALSE(r.fell);
}

}  // namespace
}  // namespace rmpwbc::sim
