// Push recovery in closed loop (ODE, emulated MIT-mode motors, estimated state): a lateral push for 20 ms in the
// middle of a right swing (T2), toward the stance (left) leg's side, so that a strong enough push can only be
// caught by a crossing step.
//
// On the shipped configuration (sim_host/config/pat.cfg, the paper's 0.6 s gait), statements that hold on every
// one of seeds 1-6 (measured over seeds 1-20: `pat-sim sweep --forces 30:120:10 --directions 90 --instants T2
// --strategies baseline,proposed,no-avoidance --seeds 20`, sim_host/README.md):
//   30 N: every strategy recovers without crossing;
//   40 N: the baseline, whose region forbids crossing, never crosses and falls; the proposed strategy crosses on
//         5 of the 6 seeds (on seed 6 its collision RMP keeps a foothold planned 2.6 cm across from being crossed)
//         and recovers more often than the baseline.
// Over seeds 1-10 at 40 N (PushRecoveryShippedGait.CollisionRmpsKeepTheCrossingStepsClear): the proposed strategy
// crosses without a collision on most seeds while the same crossing without the RMPs collides on most; measured
// (seeds 1-20, kd 60 in pat.cfg): proposed crosses without collision on 15, collides on 0; no-avoidance collides on
// 12; the paper's Fig. 4(b) case (baseline falls, no-avoidance crosses and collides, proposed crosses without a
// collision and recovers) on 8 of 20. Before kd was raised from 10 (the 0.4 s gait's value) the proposed strategy
// collided on 13 of 20 and the Fig. 4(b) case appeared on none (sim_host/README.md, "Collision RMPs in this gait's
// crossing steps"). The 0.4 s gait's Fig. 4(b) (pat-0.4s-gait.cfg, 125 N) is tested below as before.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim_host/app/pat_locomotion_scenarios.hpp"

namespace {

using rmpwbc::sim::LocomotionScenarioOptions;
using rmpwbc::sim::LocomotionScenarioResult;
using rmpwbc::sim::PushStrategy;

constexpr int kSeeds = 6;

LocomotionScenarioResult runPush(PushStrategy strategy, double force, std::uint64_t seed) {
  LocomotionScenarioOptions o;  // the shipped configuration; push_start defaults to its T2
  o.scenario = "push";
  o.push_force = force;
  o.push_direction_deg = 90.0;
  o.duration = o.push_start + 3.0;  // the paper's criterion: 3 s after the push
  o.seed = seed;
  o.strategy = strategy;
  return rmpwbc::sim::runLocomotionScenario(o);
}

std::string summary(const LocomotionScenarioResult& r) {
  return "fallen " + std::to_string(r.fallen) + " at " + std::to_string(r.fall_time) + " s, crossing steps " +
         std::to_string(r.crossing_steps) + ", collisions " + std::to_string(r.self_collisions) + " (deepest " +
         std::to_string(r.max_penetration) + " m), safety stop " + std::to_string(r.safety_stop) + " " +
         r.safety_reason;
}

TEST(PushRecoveryShippedGait, ModeratePushIsRecoveredWithoutCrossingByEveryStrategy) {
  for (PushStrategy strategy : {PushStrategy::kBaseline, PushStrategy::kProposed, PushStrategy::kNoAvoidance}) {
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const LocomotionScenarioResult r = runPush(strategy, 30.0, seed);
      SCOPED_TRACE(std::string(rmpwbc::sim::toString(strategy)) + " seed " + std::to_string(seed));
      EXPECT_TRUE(r.success()) << summary(r);
      EXPECT_EQ(r.crossing_steps, 0) << summary(r);
      EXPECT_EQ(r.self_collisions, 0u) << summary(r);
    }
  }
}

TEST(PushRecoveryShippedGait, StrongerPushNeedsTheCrossingStepTheBaselineForbids) {
  int baseline_successes = 0, proposed_successes = 0, proposed_crossing = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const LocomotionScenarioResult b = runPush(PushStrategy::kBaseline, 40.0, seed);
    const LocomotionScenarioResult p = runPush(PushStrategy::kProposed, 40.0, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_EQ(b.crossing_steps, 0) << "baseline: " << summary(b);
    EXPECT_FALSE(b.success()) << "baseline: " << summary(b);
    baseline_successes += b.success() ? 1 : 0;
    proposed_successes += p.success() ? 1 : 0;
    proposed_crossing += p.crossing_steps >= 1 ? 1 : 0;
  }
  EXPECT_GE(proposed_crossing, kSeeds - 1);
  EXPECT_GT(proposed_successes, baseline_successes);
}

// What the collision RMPs are for: at 40 N the extended region's crossing step collides without them on most seeds;
// with them the proposed strategy crosses without a collision on most seeds and recovers more often.
TEST(PushRecoveryShippedGait, CollisionRmpsKeepTheCrossingStepsClear) {
  constexpr int kCrossingSeeds = 10;
  int proposed_clear_crossings = 0, proposed_collisions = 0, proposed_successes = 0;
  int unavoided_collisions = 0, unavoided_successes = 0, fig4b_cases = 0;
  for (std::uint64_t seed = 1; seed <= kCrossingSeeds; ++seed) {
    const LocomotionScenarioResult b = runPush(PushStrategy::kBaseline, 40.0, seed);
    const LocomotionScenarioResult p = runPush(PushStrategy::kProposed, 40.0, seed);
    const LocomotionScenarioResult n = runPush(PushStrategy::kNoAvoidance, 40.0, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const bool clear_crossing = p.crossing_steps >= 1 && p.self_collisions == 0;
    proposed_clear_crossings += clear_crossing ? 1 : 0;
    proposed_collisions += p.self_collisions > 0 ? 1 : 0;
    proposed_successes += p.success() ? 1 : 0;
    unavoided_collisions += n.self_collisions > 0 ? 1 : 0;
    unavoided_successes += n.success() ? 1 : 0;
    fig4b_cases += !b.success() && b.crossing_steps == 0 && n.crossing_steps >= 1 && n.self_collisions > 0 &&
                           clear_crossing && p.success()
                       ? 1
                       : 0;
    std::printf("seed %d  proposed: %s\n         no-avoidance: %s\n", static_cast<int>(seed), summary(p).c_str(),
                summary(n).c_str());
  }
  // Measured on seeds 1-10: 9 clear crossings, 0 collisions, 9 recoveries; no-avoidance 7 collisions, 3
  // recoveries; the Fig. 4(b) case on 6. The bounds leave a margin of two to three seeds.
  EXPECT_GE(proposed_clear_crossings, 7);
  EXPECT_LE(proposed_collisions, 1);
  EXPECT_GE(unavoided_collisions, 5);
  EXPECT_GT(proposed_successes, unavoided_successes);
  EXPECT_GE(fig4b_cases, 4);
}

// The paper's Fig. 4(b) on the 0.4 s gait (push in the right swing at 2.14 s with that gait).
LocomotionScenarioResult runFig4bOnTheShorterGait(PushStrategy strategy) {
  LocomotionScenarioOptions o;
  o.config_path = RMPWBC_SOURCE_DIR "/sim_host/config/pat-0.4s-gait.cfg";
  o.scenario = "push";
  o.duration = 5.2;
  o.seed = 1;
  o.push_force = 125.0;
  o.push_direction_deg = 90.0;
  o.push_start = 2.14;
  o.strategy = strategy;
  return rmpwbc::sim::runLocomotionScenario(o);
}

TEST(PushRecoveryShorterGait, BaselineFallsWithoutACrossingStep) {
  const LocomotionScenarioResult r = runFig4bOnTheShorterGait(PushStrategy::kBaseline);
  EXPECT_TRUE(r.fallen || r.safety_stop) << summary(r);
  EXPECT_EQ(r.crossing_steps, 0) << summary(r);
}

TEST(PushRecoveryShorterGait, NoAvoidanceCrossesAndCollides) {
  const LocomotionScenarioResult r = runFig4bOnTheShorterGait(PushStrategy::kNoAvoidance);
  EXPECT_GE(r.crossing_steps, 1) << summary(r);
  EXPECT_GE(r.self_collisions, 1u) << summary(r);
}

TEST(PushRecoveryShorterGait, ProposedCrossesSafelyAndRecovers) {
  const LocomotionScenarioResult r = runFig4bOnTheShorterGait(PushStrategy::kProposed);
  EXPECT_GE(r.crossing_steps, 1) << summary(r);
  EXPECT_EQ(r.self_collisions, 0u) << summary(r);
  EXPECT_GT(r.min_capsule_clearance, 0.0) << summary(r);
  EXPECT_FALSE(r.fallen) << summary(r);
  EXPECT_FALSE(r.safety_stop) << summary(r);
  EXPECT_TRUE(r.success()) << summary(r);
}

}  // namespace
