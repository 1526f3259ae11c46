// Disturbance replanning of the footstep (LocomotionConfig::tvr_replan_velocity_error) in closed loop on pat.cfg,
// and the step report that shows it (sim_host/scenarios/pat_step_report.hpp). Seeds 101-102 are training seeds
// (scripts/tune-push-recovery.sh); the held-out seeds stay out of the suite.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_locomotion_scenario.hpp"
#include "sim_host/scenarios/pat_step_report.hpp"

namespace {

using namespace rmpwbc::sim;

std::string patConfig() { return std::string(RMPWBC_SOURCE_DIR) + "/sim_host/config/pat.cfg"; }

LocomotionScenarioResult runPush(double force, std::uint64_t seed, double replan_threshold) {
  LocomotionScenarioOptions o;
  o.scenario = "push";
  o.push_force = force;
  o.push_direction_deg = 90.0;
  o.push_start = 2.462;  // T2 of pat.cfg's gait: the middle of the right swing, the tick of its footstep plan
  o.duration = o.push_start + 3.0;
  o.seed = seed;
  o.strategy = PushStrategy::kProposed;
  o.record_steps = true;
  rmpwbc::control::LocomotionConfig config = rmpwbc::control::loadLocomotionConfig(patConfig());
  config.tvr_replan_velocity_error = replan_threshold;
  o.config = config;
  return runLocomotionScenario(o);
}

// The right swing the push lands in (lift-off before the push, touchdown after it).
const StepRecord* pushedSwing(const LocomotionScenarioResult& r, double push_start) {
  for (const StepRecord& s : r.steps) {
    if (s.foot == 1 && s.liftoff_time < push_start && s.touchdown_time > push_start) return &s;
  }
  return nullptr;
}

TEST(FootstepReplanning, SteppingInPlaceKeepsOnePlanPerSwing) {
  LocomotionScenarioOptions o;
  o.duration = 10.0;
  o.seed = 101;
  o.record_steps = true;
  const LocomotionScenarioResult r = runLocomotionScenario(o);
  ASSERT_TRUE(r.success());
  const double threshold = rmpwbc::control::loadLocomotionConfig(patConfig()).tvr_replan_velocity_error;
  ASSERT_GT(threshold, 0.0) << "pat.cfg replans on disturbances";
  ASSERT_GE(r.steps.size(), 25u);
  for (const StepRecord& s : r.steps) {
    SCOPED_TRACE("swing from " + std::to_string(s.liftoff_time) + " s");
    EXPECT_EQ(s.plans, 1);
    EXPECT_LT(s.max_plan_deviation, threshold);
  }
}

// The push starts 3 ms before the mid-swing plan: planned once, the swing lands where the undisturbed robot needed
// it and the robot falls two steps later; planned again when the velocity leaves the plan's pendulum, it lands
// where the pushed robot needs it and recovers.
TEST(FootstepReplanning, APushAtTheMidSwingPlanIsPlannedAgainAndRecovered) {
  // 70 N: since TVR's pull toward the reference is saturated at 0.15 m (tvr.max_position_error), a 50 N push is
  // recovered without replanning on one of these two seeds as well; from 70 N planning once falls on both.
  constexpr double kForce = 70.0;
  const double threshold = rmpwbc::control::loadLocomotionConfig(patConfig()).tvr_replan_velocity_error;
  for (std::uint64_t seed : {101u, 102u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const LocomotionScenarioResult once = runPush(kForce, seed, 0.0);
    const LocomotionScenarioResult again = runPush(kForce, seed, threshold);
    const StepRecord* a = pushedSwing(once, 2.462);
    const StepRecord* b = pushedSwing(again, 2.462);
    ASSERT_NE(a, nullptr);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(a->plans, 1);
    EXPECT_GT(a->max_plan_deviation, threshold);  // what the replanning reacts to
    EXPECT_GE(b->plans, 2);
    EXPECT_GT(b->plan_time, 2.462);
    EXPECT_LT(b->landing_error, 0.03);  // the retargeted swing still lands on its footstep
    // The replanned footstep is further toward the push (+y) than the one planned before it: by 0.102 m (seed 101)
    // and 0.100 m (seed 102) at 70 N with pat.cfg's threshold (pat-sim push --out: steps.csv, footstep_y_m).
    EXPECT_GT(b->footstep.y(), a->footstep.y() + 0.03);
    EXPECT_FALSE(once.success());
    EXPECT_TRUE(again.success());
  }
}

// Every landed step of the report is one of the scenario's touchdowns, at the same time and place.
TEST(StepReport, AgreesWithTheScenarioTouchdownsAndWritesOneRowPerStep) {
  const LocomotionScenarioResult r = runPush(60.0, 101, 0.08);
  int landed = 0;
  for (const StepRecord& s : r.steps) {
    if (s.touchdown_time < 0.0) continue;
    ++landed;
    bool found = false;
    for (const Touchdown& t : r.touchdowns) {
      if (t.foot == s.foot && std::abs(t.time - s.touchdown_time) < 1e-9) {
        found = true;
        EXPECT_NEAR(t.x, s.landed.x(), 1e-12);
        EXPECT_NEAR(t.y, s.landed.y(), 1e-12);
        EXPECT_NEAR(t.target_x, s.footstep.x(), 1e-12);
        EXPECT_NEAR(t.target_y, s.footstep.y(), 1e-12);
      }
    }
    EXPECT_TRUE(found) << "step landing at " << s.touchdown_time;
    EXPECT_GE(s.plans, 1);
    EXPECT_GT(s.min_capsule_distance, -0.05);
    EXPECT_GT(s.min_base_height, 0.25);
  }
  EXPECT_EQ(static_cast<std::size_t>(landed), r.touchdowns.size());
  const std::string path = std::filesystem::temp_directory_path() / ("steps-" + std::to_string(getpid()) + ".csv");
  writeStepReportCsv(r.steps, path);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << line;
  }
  EXPECT_EQ(static_cast<std::size_t>(rows), r.steps.size());
  std::filesystem::remove(path);
}

}  // namespace
