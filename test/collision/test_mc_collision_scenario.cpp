// Mini Cheetah's high-speed self-collision scenario: the manoeuvre's derivatives, that without avoidance the
// shanks collide in every cycle while the feet track, determinism per seed, the sweep's independence of the
// thread count, bad settings.
#include <gtest/gtest.h>

#include <stdexcept>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"
#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"

namespace rmpwbc::sim::mc {
namespace {

TEST(McManoeuvre, VelocityAndAccelerationAreTheDerivativesOfThePosition) {
  const Manoeuvre m;
  std::array<wbc::PointReference, kNumFeet> a{}, b{}, c{};
  constexpr double h = 1e-6;
  for (double t : {0.0, 0.013, 0.031, 0.77}) {
    manoeuvreFeet(m, t - h, a);
    manoeuvreFeet(m, t, b);
    manoeuvreFeet(m, t + h, c);
    for (std::size_t f = 0; f < a.size(); ++f) {
      EXPECT_LT(((c[f].position - a[f].position) / (2 * h) - b[f].velocity).norm(), 1e-6);
      EXPECT_LT(((c[f].velocity - a[f].velocity) / (2 * h) - b[f].acceleration).norm(), 1e-3);
    }
  }
  // Periodic, and the left/right (front/hind) feet mirror each other.
  manoeuvreFeet(m, 0.01, a);
  manoeuvreFeet(m, 0.01 + m.period, b);
  for (std::size_t f = 0; f < a.size(); ++f) EXPECT_LT((a[f].position - b[f].position).norm(), 1e-12);
  EXPECT_NEAR(a[0].position.y(), -a[1].position.y(), 1e-15);
  EXPECT_NEAR(a[0].position.x(), -a[2].position.x(), 1e-15);
}

TEST(McScenario, WithoutAvoidanceTheShanksCollideInEveryCycle) {
  TrialSettings s;
  s.method = CollisionMethod::kNone;
  s.duration = 0.5;  // 10 cycles
  const TrialResult r = runTrial(s);
  const auto pairs = collisionPairs();
  ASSERT_EQ(pairs.size(), 24u);
  // The four neighbouring shank pairs (front left/right, hind left/right, left front/hind, right front/hind).
  int neighbour_pairs = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::string a = Robot::kDescription.capsules[static_cast<std::size_t>(pairs[p].first)].name;
    const std::string b = Robot::kDescription.capsules[static_cast<std::size_t>(pairs[p].second)].name;
    const bool shanks = a.find("shank") != std::string::npos && b.find("shank") != std::string::npos;
    const bool diagonal = (a.find("front_right") == 0 && b.find("hind_left") == 0) ||
                          (a.find("front_left") == 0 && b.find("hind_right") == 0);
    if (shanks && !diagonal) {
      ++neighbour_pairs;
      EXPECT_GE(r.instances_per_pair[p], 9) << a << " - " << b;
      EXPECT_LE(r.instances_per_pair[p], 11) << a << " - " << b;
    }
  }
  EXPECT_EQ(neighbour_pairs, 4);
  EXPECT_GE(r.collision_instances, 36);
  EXPECT_GT(r.max_penetration, 0.01);
  // The feet do follow the manoeuvre: the collisions are the manoeuvre's, not a tracking failure.
  EXPECT_LT(r.mean_tracking_error, 0.002);
  EXPECT_EQ(r.controller_error_ticks, 0);
  // ... and the start is collision-free.
  ASSERT_FALSE(r.collision_points.empty());
  EXPECT_GT(r.collision_points.front().time, 0.005);
}

TEST(McScenario, DeterministicPerSeed) {
  TrialSettings s;
  s.method = CollisionMethod::kRmp;
  setAlpha(s, 200.0);  // a trial's gains are its params now; alpha alone is only the label on Fig. 6's axis
  s.duration = 0.1;
  s.record = true;
  s.seed = 3;
  const TrialResult a = runTrial(s);
  const TrialResult b = runTrial(s);
  EXPECT_EQ(a.collision_instances, b.collision_instances);
  EXPECT_EQ(a.mean_tracking_error, b.mean_tracking_error);  // bit-identical
  ASSERT_EQ(a.record.actual.size(), b.record.actual.size());
  for (std::size_t k = 0; k < a.record.actual.size(); ++k)
    for (std::size_t f = 0; f < a.record.actual[k].size(); ++f)
      ASSERT_EQ(a.record.actual[k][f], b.record.actual[k][f]) << "tick " << k;
  s.seed = 4;
  const TrialResult c = runTrial(s);
  EXPECT_NE(a.mean_tracking_error, c.mean_tracking_error);
}

TEST(McSweep, ResultsDoNotDependOnTheThreadCount) {
  CollisionSweep sweep;
  sweep.alphas = {50.0, 500.0};
  sweep.top_view_alpha = 50.0;
  sweep.trial.duration = 0.1;
  const auto one = runCollisionSweep(sweep, 1);
  const auto two = runCollisionSweep(sweep, 2);
  ASSERT_EQ(one.size(), 7u);
  ASSERT_EQ(two.size(), 7u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].method, two[i].method);
    EXPECT_EQ(one[i].alpha, two[i].alpha);
    EXPECT_EQ(one[i].collision_instances, two[i].collision_instances);
    EXPECT_EQ(one[i].mean_tracking_error, two[i].mean_tracking_error);
    EXPECT_EQ(one[i].cbf_infeasible_ticks, two[i].cbf_infeasible_ticks);
  }
  EXPECT_EQ(one[0].method, CollisionMethod::kNone);
}

TEST(McScenario, BadSettingsAreRefused) {
  TrialSettings s;
  s.duration = 0.0;
  EXPECT_THROW(runTrial(s), std::invalid_argument);
  s = TrialSettings{};
  s.physics_step = 0.0003;
  EXPECT_THROW(runTrial(s), std::invalid_argument);
  s = TrialSettings{};
  s.alpha = -1.0;
  EXPECT_THROW(runTrial(s), std::invalid_argument);
  s = TrialSettings{};
  s.manoeuvre.height = 0.6;  // beyond the legs' 0.409 m reach
  EXPECT_THROW(runTrial(s), std::runtime_error);
  CollisionSweep sweep;
  sweep.alphas = {};
  EXPECT_THROW(validateCollisionSweep(sweep), std::invalid_argument);
  sweep = CollisionSweep{};
  sweep.alphas = {10.0, 10.0};
  sweep.top_view_alpha = 10.0;
  EXPECT_THROW(validateCollisionSweep(sweep), std::invalid_argument);
  sweep = CollisionSweep{};
  sweep.methods = {CollisionMethod::kNone};
  EXPECT_THROW(validateCollisionSweep(sweep), std::invalid_argument);
  sweep = CollisionSweep{};
  sweep.top_view_alpha = 3.0;
  EXPECT_THROW(validateCollisionSweep(sweep), std::invalid_argument);
}

}  // namespace
}  // namespace rmpwbc::sim::mc
