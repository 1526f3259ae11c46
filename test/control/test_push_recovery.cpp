// The paper's Fig. 4(b) case in closed loop (ODE, emulated MIT-mode motors, estimated state): a 125 N lateral push
// for 20 ms during a right swing, toward the stance (left) leg's side, so that recovery needs a crossing step.
// The three strategies must end as the paper reports: baseline falls, no-avoidance crosses and collides, proposed
// crosses without a collision and recovers. Deterministic: fixed seed, fixed configuration (sim_host/config/pat.cfg).
#include <gtest/gtest.h>

#include <string>

#include "sim_host/app/pat_locomotion_scenarios.hpp"

namespace {

using rmpwbc::sim::LocomotionScenarioOptions;
using rmpwbc::sim::LocomotionScenarioResult;
using rmpwbc::sim::PushStrategy;

LocomotionScenarioResult runPush(PushStrategy strategy) {
  LocomotionScenarioOptions o;
  o.scenario = "push";
  o.duration = 5.2;  // the paper's criterion: 3 s after the push
  o.seed = 1;
  o.push_force = 125.0;
  o.push_direction_deg = 90.0;
  o.push_start = 2.14;
  o.strategy = strategy;
  return rmpwbc::sim::runLocomotionScenario(o);
}

std::string summary(const LocomotionScenarioResult& r) {
  return "fallen " + std::to_string(r.fallen) + " at " + std::to_string(r.fall_time) + " s, crossing steps " +
         std::to_string(r.crossing_steps) + ", collisions " + std::to_string(r.self_collisions) + " (deepest " +
         std::to_string(r.max_penetration) + " m), safety stop " + std::to_string(r.safety_stop) + " " +
         r.safety_reason;
}

TEST(PushRecovery, BaselineFallsWithoutACrossingStep) {
  const LocomotionScenarioResult r = runPush(PushStrategy::kBaseline);
  EXPECT_TRUE(r.fallen || r.safety_stop) << summary(r);
  EXPECT_EQ(r.crossing_steps, 0) << summary(r);
}

TEST(PushRecovery, NoAvoidanceCrossesAndCollides) {
  const LocomotionScenarioResult r = runPush(PushStrategy::kNoAvoidance);
  EXPECT_GE(r.crossing_steps, 1) << summary(r);
  EXPECT_GE(r.self_collisions, 1u) << summary(r);
}

TEST(PushRecovery, ProposedCrossesSafelyAndRecovers) {
  const LocomotionScenarioResult r = runPush(PushStrategy::kProposed);
  EXPECT_GE(r.crossing_steps, 1) << summary(r);
  EXPECT_EQ(r.self_collisions, 0u) << summary(r);
  EXPECT_GT(r.min_capsule_clearance, 0.0) << summary(r);
  EXPECT_FALSE(r.fallen) << summary(r);
  EXPECT_FALSE(r.safety_stop) << summary(r);
  EXPECT_TRUE(r.success()) << summary(r);
}

}  // namespace
