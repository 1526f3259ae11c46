// Push recovery in closed loop (ODE, emulated MIT-mode motors, estimated state): a lateral push for 20 ms in the
// middle of a right swing (T2), toward the stance (left) leg's side, so that a strong enough push can only be
// caught by a crossing step.
//
// On the shipped configuration (sim_host/config/pat.cfg, the paper's 0.6 s gait), statements that hold on every
// one of seeds 1-6 (measured over seeds 1-20: `pat-sim sweep --forces 30:120:10 --directions 90 --instants T2
// --strategies baseline,proposed,no-avoidance --seeds 20`, docs/results/push-fig4b-paper-gait/README.md):
//   30 N: every strategy recovers without crossing;
//   40 N: the baseline, whose region forbids crossing, never crosses and falls; the proposed strategy crosses on
//         5 of the 6 seeds (on seed 6 its collision RMP keeps a foothold planned 2.6 cm across from being crossed)
//         and recovers more often than the baseline.
// Over 36-44 N and seeds 1-10 (PushRecoveryShippedGait.CollisionRmpsKeepTheCrossingStepsClearOverTheCrossingWindow,
// run as a branched sweep): the proposed strategy crosses without a collision on most pushes while the same
// crossing without the RMPs collides on about half; at 40 N on seeds 1-20 (kd 60 in pat.cfg): proposed crosses
// without collision on 15, collides on 0; no-avoidance collides on 12; the paper's Fig. 4(b) case (baseline falls,
// no-avoidance crosses and collides, proposed crosses without a collision and recovers) on 8 of 20. Before kd was
// raised from 10 (the 0.4 s gait's value) the proposed strategy collided on 13 of 20 and the Fig. 4(b) case
// appeared on none (docs/results/push-fig4b-paper-gait/README.md, "Collision RMPs in this gait's
// crossing steps"). The 0.4 s gait's Fig. 4(b) (pat-0.4s-gait.cfg, 125 N) is tested below as before.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sim_host/scenarios/pat_locomotion_scenario.hpp"
#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_branching.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_figures.hpp"

namespace {

using namespace rmpwbc::sim;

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

// What the collision RMPs are for, over the force window where the crossing step decides (36-44 N: below it no
// strategy needs to cross, above it every strategy falls): the extended region's crossing steps collide without
// the RMPs on about half of the pushes; with them the proposed strategy crosses without a collision and recovers
// more often. Run as a sweep (one lead-in per seed and strategy, branched at the push).
// Measured on seeds 1-10 at 36:44:2 N (out of `pat-sim sweep --forces 32:48:2 --directions 90 --instants T2
// --strategies baseline,proposed,no-avoidance --seeds 20`): 50 pushes; proposed crossed clear on 31, collided on
// 1, recovered on 32; no-avoidance collided on 26, recovered on 21; baseline recovered on 2; the Fig. 4(b) case on
// 12 (per force on seeds 1-20: 4, 0, 8, 2, 2 of 20 at 36, 38, 40, 42, 44 N). The bounds leave margins of 5-8.
TEST(PushRecoveryShippedGait, CollisionRmpsKeepTheCrossingStepsClearOverTheCrossingWindow) {
  PushSweep sweep;
  sweep.forces = rangeValues({36.0, 44.0, 2.0});
  sweep.directions_deg = {90.0};
  sweep.instants = {PushInstant::kT2};
  sweep.strategies = {PushStrategy::kBaseline, PushStrategy::kProposed, PushStrategy::kNoAvoidance};
  sweep.seeds = 10;
  const PushSweepPlan plan = planPushSweep(sweep);
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("rmpwbc-crossing-window-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  BranchedSweepOptions options;
  options.jobs = 2;
  options.folder = folder.string();
  const BranchedSweepRun run = runBranchedPushSweep(plan, options, {});
  std::filesystem::remove_all(folder);
  ASSERT_TRUE(run.complete());
  std::vector<PushTrialResult> results;
  for (const auto& r : run.results) results.push_back(*r);
  int proposed_clear_crossings = 0, proposed_collisions = 0, proposed_successes = 0;
  int unavoided_collisions = 0, unavoided_successes = 0, baseline_crossings = 0;
  for (const PushTrialResult& r : results) {
    const bool collided = r.collisions > 0;
    switch (r.trial.strategy) {
      case PushStrategy::kBaseline: baseline_crossings += r.crossing_steps > 0 ? 1 : 0; break;
      case PushStrategy::kProposed:
        proposed_clear_crossings += r.crossing_steps > 0 && !collided ? 1 : 0;
        proposed_collisions += collided ? 1 : 0;
        proposed_successes += r.success ? 1 : 0;
        break;
      case PushStrategy::kNoAvoidance:
        unavoided_collisions += collided ? 1 : 0;
        unavoided_successes += r.success ? 1 : 0;
        break;
    }
  }
  int fig4b_cases = 0;
  for (const Fig4bRow& row : fig4bCases(results)) fig4b_cases += row.cases;
  std::printf("50 pushes: proposed clear crossings %d, collisions %d, recoveries %d; no-avoidance collisions %d, "
              "recoveries %d; Fig. 4(b) cases %d\n%s",
              proposed_clear_crossings, proposed_collisions, proposed_successes, unavoided_collisions,
              unavoided_successes, fig4b_cases, formatFig4bCases(fig4bCases(results)).c_str());
  EXPECT_EQ(baseline_crossings, 0);  // its region forbids crossing
  EXPECT_GE(proposed_clear_crossings, 24);
  EXPECT_LE(proposed_collisions, 5);
  EXPECT_GE(unavoided_collisions, 18);
  EXPECT_GE(proposed_successes, unavoided_successes + 5);
  EXPECT_GE(fig4b_cases, 6);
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
