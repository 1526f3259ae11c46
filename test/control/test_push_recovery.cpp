// Push recovery in closed loop (ODE, emulated MIT-mode motors, estimated state): lateral pushes for 20 ms toward
// the stance (left) leg's side, so that a strong enough push can only be caught by a crossing step.
//
// On the shipped configuration (sim_host/config/pat.cfg, the paper's 0.6 s gait), on TRAINING seeds (101-110: the
// seeds the configuration was tuned on, scripts/tune-push-recovery.sh; the held-out seeds 201-220 and the push
// sweep's seeds 1-5 stay out of the suite):
//   20 N in the right swing (T2): every strategy recovers without crossing (measured on seeds 101-106: at 25 N the
//   baseline already fell on 1 of 6, at 30 N on 2; 20 N is the moderate push all three catch);
//   80 N in the double stance before the right swing (T1), the paper's Fig. 4(b) case: the baseline, whose region
//   forbids crossing, falls; the extended region crosses, and collides without the collision RMPs far more often
//   than with them; the case itself (per seed: baseline falls, no-avoidance collides, proposed crosses clear and
//   recovers) on a share of the seeds. Run as a branched sweep. Why T1 and not T2: with footstep replanning the
//   proposed strategy catches a push in the right swing up to 120 N on every held-out seed, crossing only from
//   100 N and so shallowly that the shanks stay apart without the RMPs (docs/experiments/push-recovery.md, "After the push").
// The 0.4 s gait's Fig. 4(b) (pat-0.4s-gait.cfg, 125 N) is tested below as before.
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

constexpr std::uint64_t kFirstTrainingSeed = 101;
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
    for (std::uint64_t seed = kFirstTrainingSeed; seed < kFirstTrainingSeed + kSeeds; ++seed) {
      const LocomotionScenarioResult r = runPush(strategy, 20.0, seed);
      SCOPED_TRACE(std::string(rmpwbc::sim::toString(strategy)) + " seed " + std::to_string(seed));
      EXPECT_TRUE(r.success()) << summary(r);
      EXPECT_EQ(r.crossing_steps, 0) << summary(r);
      EXPECT_EQ(r.self_collisions, 0u) << summary(r);
    }
  }
}

// The paper's Fig. 4(b) case on pat.cfg, as a branched sweep over training seeds: 80 N at T1 (the double stance
// before the right swing), toward the left stance foot. Measured with pat.cfg on seeds 101-110 (`pat-sim sweep
// --forces 80 --directions 90 --instants T1 --strategies baseline,proposed,no-avoidance --seeds 10 --first-seed
// 101`): the baseline fell on 10 without crossing; the proposed strategy crossed on 10 and recovered on 9, collided on
// none; no-avoidance crossed on 10 and collided on 7; the Fig. 4(b) case on 6. The bounds leave margins of 1-2.
TEST(PushRecoveryShippedGait, TheCrossingStepThatCatchesADoubleStancePushNeedsTheCollisionRmps) {
  PushSweep sweep;
  sweep.forces = {80.0};
  sweep.directions_deg = {90.0};
  sweep.instants = {PushInstant::kT1};
  sweep.strategies = {PushStrategy::kBaseline, PushStrategy::kProposed, PushStrategy::kNoAvoidance};
  sweep.seeds = 10;
  sweep.first_seed = kFirstTrainingSeed;
  const PushSweepPlan plan = planPushSweep(sweep);
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("rmpwbc-crossing-case-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  BranchedSweepOptions options;
  options.jobs = 2;
  options.folder = folder.string();
  const BranchedSweepRun run = runBranchedPushSweep(plan, options, {});
  std::filesystem::remove_all(folder);
  ASSERT_TRUE(run.complete());
  std::vector<PushTrialResult> results;
  for (const auto& r : run.results) results.push_back(*r);
  int baseline_falls = 0, baseline_crossings = 0;
  int proposed_clear_recoveries = 0, proposed_collisions = 0, unavoided_collisions = 0;
  for (const PushTrialResult& r : results) {
    const bool collided = r.collisions > 0;
    switch (r.trial.strategy) {
      case PushStrategy::kBaseline:
        baseline_falls += r.fallen ? 1 : 0;
        baseline_crossings += r.crossing_steps > 0 ? 1 : 0;
        break;
      case PushStrategy::kProposed:
        proposed_clear_recoveries += r.crossing_steps > 0 && r.success ? 1 : 0;
        proposed_collisions += collided ? 1 : 0;
        break;
      case PushStrategy::kNoAvoidance: unavoided_collisions += collided ? 1 : 0; break;
    }
  }
  int fig4b_cases = 0;
  for (const Fig4bRow& row : fig4bCases(results)) fig4b_cases += row.cases;
  std::printf("10 pushes: baseline falls %d; proposed crossed and recovered clear %d, collided %d; no-avoidance "
              "collided %d; Fig. 4(b) cases %d\n%s",
              baseline_falls, proposed_clear_recoveries, proposed_collisions, unavoided_collisions, fig4b_cases,
              formatFig4bCases(fig4bCases(results)).c_str());
  EXPECT_EQ(baseline_crossings, 0);  // its region forbids crossing
  EXPECT_GE(baseline_falls, 9);
  EXPECT_GE(proposed_clear_recoveries, 7);
  EXPECT_LE(proposed_collisions, 1);
  EXPECT_GE(unavoided_collisions, 5);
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
