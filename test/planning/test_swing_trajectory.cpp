// Minimum-jerk polynomials and the swing trajectory: boundary conditions, jerk optimality, apex, and mid-swing
// re-planning that is continuous up to acceleration.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "firmware/planning/quintic_polynomial.hpp"
#include "firmware/planning/swing_trajectory.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::planning {
namespace {

void expectMotion(const ScalarMotion& a, const ScalarMotion& b, double tol) {
  EXPECT_NEAR(a.position, b.position, tol);
  EXPECT_NEAR(a.velocity, b.velocity, tol);
  EXPECT_NEAR(a.acceleration, b.acceleration, tol);
}

TEST(QuinticPolynomial, MeetsBothBoundaryStates) {
  const std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_real_distribution<double> duration(0.02, 1.0);
  for (int i = 0; i < 200; ++i) {
    ScalarMotion a;
    a.position = u(rng);
    a.velocity = u(rng);
    a.acceleration = u(rng);
    ScalarMotion b;
    b.position = u(rng);
    b.velocity = u(rng);
    b.acceleration = u(rng);
    const double t = duration(rng);
    const QuinticPolynomial q(a, b, t);
    expectMotion(q.evaluate(0.0), a, 1e-9);
    expectMotion(q.evaluate(t), b, 1e-7 / (t * t));
  }
}

TEST(QuinticPolynomial, RestToRestIsTheMinimumJerkProfile) {
  const QuinticPolynomial q({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  const auto& c = q.coefficients();
  EXPECT_NEAR(c[3], 10.0, 1e-12);
  EXPECT_NEAR(c[4], -15.0, 1e-12);
  EXPECT_NEAR(c[5], 6.0, 1e-12);
  // Any admissible perturbation (vanishing with its first two derivatives at both ends) raises the jerk integral.
  auto jerk_integral = [&](double eps) {
    double sum = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) / n;
      const double jerk = 6.0 * c[3] + 24.0 * c[4] * t + 60.0 * c[5] * t * t;
      // d^3/dt^3 of eps t^3 (1 - t)^3 = eps (6 - 72 t + 180 t^2 - 120 t^3)
      const double perturbation = eps * (6.0 - 72.0 * t + 180.0 * t * t - 120.0 * t * t * t);
      sum += (jerk + perturbation) * (jerk + perturbation) / n;
    }
    return sum;
  };
  const double best = jerk_integral(0.0);
  EXPECT_NEAR(best, 720.0, 1e-3);  // the known optimum 720 x^2 / T^5
  for (double eps : {-1.0, -0.1, 0.1, 1.0}) EXPECT_GT(jerk_integral(eps), best);
}

TEST(SwingTrajectory, LiftsOffAndLandsAtRestThroughTheApex) {
  SwingTrajectory swing;
  const Eigen::Vector3d liftoff(0.1, -0.09, 0.0);
  const Eigen::Vector3d target(0.25, -0.12, 0.02);
  ASSERT_EQ(swing.start(liftoff, target, 2.0, 0.228), SwingStatus::kOk);
  const SwingSample s0 = swing.evaluate(2.0);
  const SwingSample s1 = swing.evaluate(2.228);
  EXPECT_TRUE(s0.position.isApprox(liftoff, 1e-12));
  EXPECT_LT(s0.velocity.norm() + s0.acceleration.norm(), 1e-12);
  EXPECT_LT((s1.position - target).norm(), 1e-9);
  EXPECT_LT(s1.velocity.norm(), 1e-8);
  EXPECT_LT(s1.acceleration.norm(), 1e-6);
  EXPECT_NEAR(swing.evaluate(2.114).position.z(), 0.02 + 0.05, 1e-12);  // apex above the higher end
  for (int i = 0; i <= 100; ++i) {
    const double z = swing.evaluate(2.0 + 0.228 * i / 100.0).position.z();
    EXPECT_GE(z, -1e-12);
    EXPECT_LE(z, 0.07 + 1e-12);
  }
  EXPECT_EQ(swing.start(liftoff, target, 0.0, 0.0), SwingStatus::kInvalidInput);
}

TEST(SwingTrajectory, RetargetMidSwingIsContinuousUpToAcceleration) {
  const std::uint64_t seed = 424242;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::uniform_real_distribution<double> when(0.05, 0.95);
  for (int trial = 0; trial < 100; ++trial) {
    SwingTrajectory swing;
    const double t0 = 1.0;
    const double duration = 0.228;
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order: last argument first.
    const double end_y = u(rng);
    const double end_x = u(rng);
    swing.start(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(end_x, end_y, 0.0), t0, duration);
    // Two re-plans at random times (ordered), one possibly before and one after the apex.
    double a = when(rng);
    double b = when(rng);
    if (a > b) std::swap(a, b);
    for (double fraction : {a, b}) {
      const double t = t0 + fraction * duration;
      const SwingSample before = swing.evaluate(t);
      const double target_z = u(rng);
      const double target_y = u(rng);
      const double target_x = u(rng);
      const Eigen::Vector3d target(target_x, target_y, 0.3 * target_z);
      const SwingStatus status = swing.retarget(target, t);
      if (t0 + duration - t < swing.parameters().min_replan_time) {
        EXPECT_EQ(status, SwingStatus::kTooLateToReplan);
        continue;
      }
      ASSERT_EQ(status, SwingStatus::kOk);
      const SwingSample after = swing.evaluate(t);
      EXPECT_LT((after.position - before.position).norm(), 1e-12);
      EXPECT_LT((after.velocity - before.velocity).norm(), 1e-10);
      EXPECT_LT((after.acceleration - before.acceleration).norm(), 1e-8);
      // The re-planned trajectory itself is smooth around t: central differences agree with the derivatives.
      const double h = 1e-6;
      const SwingSample plus = swing.evaluate(t + h);
      EXPECT_LT(((plus.position - after.position) / h - after.velocity).norm(), 1e-3);
    }
    const SwingSample end = swing.evaluate(t0 + duration);
    EXPECT_LT((end.position - swing.target()).norm(), 1e-8);
    EXPECT_LT(end.velocity.norm(), 1e-6);
    EXPECT_LT(end.acceleration.norm(), 1e-4);
  }
}

TEST(SwingTrajectory, RefusesToReplanAtTouchdown) {
  SwingTrajectory swing;
  EXPECT_EQ(swing.retarget(Eigen::Vector3d::Zero(), 0.0), SwingStatus::kNotStarted);
  swing.start(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.0, 0.0), 0.0, 0.2);
  EXPECT_EQ(swing.retarget(Eigen::Vector3d(0.2, 0.0, 0.0), 0.195), SwingStatus::kTooLateToReplan);
  EXPECT_EQ(swing.retarget(Eigen::Vector3d(std::nan(""), 0.0, 0.0), 0.1), SwingStatus::kInvalidInput);
  EXPECT_DOUBLE_EQ(swing.target().x(), 0.1);
}

TEST(SwingTrajectory, AllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  SwingTrajectory swing;
  Eigen::internal::set_is_malloc_allowed(false);
  test::AllocationScope scope;
  swing.start(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.0, 0.0), 0.0, 0.2);
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    if (i == 50) swing.retarget(Eigen::Vector3d(0.15, 0.02, 0.0), 0.1);
    sum += swing.evaluate(0.002 * i).position.x();
  }
  const std::size_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
}  // namespace rmpwbc::planning
