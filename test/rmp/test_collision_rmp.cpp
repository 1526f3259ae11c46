// The collision RMP against the paper's formulas and its qualitative properties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/rmp/collision_rmp.hpp"
#include "firmware/rmp/collision_rmp_set.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc::rmp;

// The paper's equations written out literally (independent of the implementation's overflow-safe forms).
double paperSigma(double xd, double vd) { return 1.0 - 1.0 / (1.0 + std::exp(-xd / vd)); }
double paperG(double x, double r) { return x <= r ? x * x / (r * r) - 2.0 * x / r + 1.0 : 0.0; }
double paperAccel(double x, double xd, const CollisionRmpParams& p) {
  return p.kp * std::exp(-x / p.lp) - p.kd * paperSigma(xd, p.vd) * xd / (x / p.ld + p.eps_d);
}
double paperMetric(double x, double xd, const CollisionRmpParams& p) {
  return paperSigma(xd, p.vd) * paperG(x, p.r) * p.mu / (x / p.lm + p.eps_m);
}

TEST(CollisionRmp, MatchesThePaperFormulasOnRandomStates) {
  const std::uint64_t seed = 11;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xs(0.0, 0.15), xds(-2.0, 2.0);
  CollisionRmpParams p;
  for (int i = 0; i < 2000; ++i) {
    const double x = xs(rng);
    const double xd = xds(rng);
    const auto v = evaluateCollisionRmp(x, xd, p);
    ASSERT_NEAR(v.accel, paperAccel(x, xd, p), 1e-12 * (1.0 + std::abs(v.accel))) << "seed " << seed << " " << i;
    ASSERT_NEAR(v.metric, paperMetric(x, xd, p), 1e-12 * (1.0 + v.metric));
    ASSERT_NEAR(v.force, v.metric * v.accel, 1e-12 * (1.0 + std::abs(v.force)));
    ASSERT_NEAR(v.sigma, paperSigma(xd, p.vd), 1e-14);
  }
  // The gate sigma is finite for extreme velocities (no overflow): ~1 approaching fast, ~0 separating fast.
  EXPECT_NEAR(collisionApproachGate(-1e6, p.vd), 1.0, 1e-15);
  EXPECT_NEAR(collisionApproachGate(1e6, p.vd), 0.0, 1e-15);
}

TEST(CollisionRmp, DistanceGateIsContinuousAtRAndZeroBeyond) {
  CollisionRmpParams p;
  EXPECT_NEAR(collisionDistanceGate(p.r, p.r), 0.0, 1e-15);
  EXPECT_NEAR(collisionDistanceGate(p.r - 1e-9, p.r), 0.0, 1e-15);
  EXPECT_EQ(collisionDistanceGate(p.r + 1e-12, p.r), 0.0);
  // C1: the slope approaches 0 from the left, g(0) = 1.
  const double h = 1e-6;
  EXPECT_NEAR((collisionDistanceGate(p.r, p.r) - collisionDistanceGate(p.r - h, p.r)) / h, 0.0, 1e-3);
  EXPECT_NEAR(collisionDistanceGate(0.0, p.r), 1.0, 1e-15);
  for (double x = p.r; x < 1.0; x += 0.01) {
    EXPECT_EQ(evaluateCollisionRmp(x + 1e-9, -0.5, p).metric, 0.0) << x;
  }
  // Metric continuous across r for any approach speed.
  EXPECT_NEAR(evaluateCollisionRmp(p.r - 1e-9, -1.0, p).metric, 0.0, 1e-12);
}

TEST(CollisionRmp, RepulsionAndMetricGrowAsDistanceShrinks) {
  CollisionRmpParams p;
  for (double xd : {-1.0, -0.2, 0.0}) {
    double prev_accel = -1e9, prev_metric = -1e9;
    for (double x = p.r; x >= 0.0; x -= 0.001) {
      const auto v = evaluateCollisionRmp(x, xd, p);
      EXPECT_GT(v.accel, prev_accel) << x << " " << xd;
      EXPECT_GE(v.metric, prev_metric) << x << " " << xd;
      EXPECT_GT(v.accel, 0.0);  // always repulsive while approaching or at rest
      prev_accel = v.accel;
      prev_metric = v.metric;
    }
  }
  // Penetration keeps it finite and repulsive.
  const auto v = evaluateCollisionRmp(-0.01, -0.5, p);
  EXPECT_TRUE(std::isfinite(v.accel) && std::isfinite(v.metric));
  EXPECT_GT(v.accel, p.kp);
}

TEST(CollisionRmp, MetricFadesWhenCapsulesMoveApart) {
  CollisionRmpParams p;
  const double x = 0.02;
  double prev = 1e9;
  for (double xd = -2.0; xd <= 2.0; xd += 0.05) {
    const double m = evaluateCollisionRmp(x, xd, p).metric;
    EXPECT_LT(m, prev) << xd;
    prev = m;
  }
  EXPECT_LT(evaluateCollisionRmp(x, 2.0, p).metric, 1e-6 * evaluateCollisionRmp(x, -2.0, p).metric);
  // Damping only brakes approach: the damping part is zero-ish when separating fast, positive when approaching.
  const double no_damping = p.kp * std::exp(-x / p.lp);
  EXPECT_GT(evaluateCollisionRmp(x, -1.0, p).accel, no_damping);
  EXPECT_LT(std::abs(evaluateCollisionRmp(x, 2.0, p).accel - no_damping), 1e-6);
}

TEST(CollisionRmpSet, PullsBackEveryActivePairAndRespectsCapacity) {
  const std::uint64_t seed = 12;
  std::mt19937_64 rng(seed);
  constexpr int kNv = 12;
  CollisionRmpSet<kNv, 4> set;
  CollisionRmpParams p;
  NaturalRmp<kNv> expected;
  for (int i = 0; i < 4; ++i) {
    auto* e = set.add();
    ASSERT_NE(e, nullptr);
    e->task.x = 0.01 * (i + 1);
    e->task.xd = -0.3;
    e->task.J = rmpwbc::test::randomMatrix<1, kNv>(rng);
    e->task.jdot_qdot = 0.1 * i;
    const auto v = evaluateCollisionRmp(e->task.x, e->task.xd, p);
    expected.f += e->task.J.transpose() * (v.force - v.metric * e->task.jdot_qdot);
    expected.M += e->task.J.transpose() * v.metric * e->task.J;
  }
  EXPECT_EQ(set.add(), nullptr);
  EXPECT_EQ(set.activeCount(), 4);
  NaturalRmp<kNv> root;
  set.evaluateAndPullback(p, root);
  EXPECT_LT((root.f - expected.f).norm(), 1e-10 * expected.f.norm()) << "seed " << seed;
  EXPECT_LT((root.M - expected.M).norm(), 1e-10 * expected.M.norm());
  set.clear();
  EXPECT_EQ(set.activeCount(), 0);
}

}  // namespace
