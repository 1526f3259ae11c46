// Detectors on constructed cases: segment distance against brute force, self-collision events, falls.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "sim_host/detectors/fall_detector.hpp"
#include "sim_host/detectors/segment_distance.hpp"
#include "sim_host/detectors/self_collision_detector.hpp"
#include "test/sim/test_robot.hpp"

namespace rmpwbc::sim {
namespace {

TEST(SegmentDistance, MatchesDenseSampling) {
  const std::uint64_t seed = 21;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for a constructor's
  // arguments: last first.
  auto rv = [&] {
    const double z = u(rng);
    const double y = u(rng);
    const double x = u(rng);
    return Eigen::Vector3d(x, y, z);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p0 = rv();
    const Eigen::Vector3d p1 = trial % 7 == 0 ? p0 : rv();
    Eigen::Vector3d q0 = rv();
    Eigen::Vector3d q1 = rv();
    if (trial % 5 == 0) q1 = q0 + (p1 - p0) * 0.7;  // parallel
    const auto c = closestPointsOfSegments(p0, p1, q0, q1);
    double best = 1e9;
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d a = p0 + (p1 - p0) * (double(i) / n);
      // exact distance from a point to the second segment
      const Eigen::Vector3d w = q1 - q0;
      const double t = w.squaredNorm() > 0 ? std::clamp((a - q0).dot(w) / w.squaredNorm(), 0.0, 1.0) : 0.0;
      best = std::min(best, (a - (q0 + t * w)).norm());
    }
    EXPECT_LE(c.distance, best + 1e-12) << "seed " << seed << " trial " << trial;
    EXPECT_GE(c.distance, best - 2.0 * (p1 - p0).norm() / n) << "seed " << seed << " trial " << trial;
    EXPECT_NEAR((c.point_a - c.point_b).norm(), c.distance, 1e-12);
  }
}

TEST(SelfCollisionDetector, PairsSkipParentAndChild) {
  const auto& d = test::kTestBiped;
  SelfCollisionDetector det(d.bodies, d.capsules);
  // Four capsules (thigh, shank per leg): same-leg thigh/shank are parent/child, so 4 cross-leg pairs.
  EXPECT_EQ(det.numPairs(), 4);
}

TEST(SelfCollisionDetector, CountsCrossingShanksOnceWithTimeAndPair) {
  const auto& d = test::kTestBiped;
  SelfCollisionDetector det(d.bodies, d.capsules);
  std::array<Eigen::Vector3d, 7> origins;
  std::array<Eigen::Matrix3d, 7> rotations;
  origins.fill(Eigen::Vector3d(0, 0, 10));  // everything far apart...
  rotations.fill(Eigen::Matrix3d::Identity());
  for (int i = 0; i < 7; ++i) origins[i].x() = 5.0 * i;
  // ... except the two shanks (bodies 3 and 6), brought together over time: 0.1 m apart, then crossing.
  double t = 0.0;
  for (int k = 0; k < 30; ++k, t += 0.001) {
    const double gap = k < 10 ? 0.1 : (k < 20 ? 0.02 : 0.1);  // radii 0.015 + 0.015 = 0.03
    origins[3] = Eigen::Vector3d(0, 0, 1);
    origins[6] = Eigen::Vector3d(0, gap, 1);
    det.update(t, origins, rotations);
  }
  EXPECT_EQ(det.eventCount(), 1u);
  EXPECT_EQ(det.stepsInCollision(), 10u);
  ASSERT_EQ(det.storedEvents(), 1);
  const auto& e = det.event(0);
  EXPECT_NEAR(e.time, 0.010, 1e-12);
  EXPECT_NEAR(e.end_time, 0.020, 1e-12);
  EXPECT_STREQ(e.name_a, "l_shank_capsule");
  EXPECT_STREQ(e.name_b, "r_shank_capsule");
  EXPECT_NEAR(e.max_penetration, 0.01, 1e-12);
  EXPECT_NEAR(det.minimumClearance(), -0.01, 1e-12);
}

TEST(FallDetector, LatchesBelowTheThreshold) {
  FallDetector f;
  EXPECT_FALSE(f.update(0.0, 0.40));
  EXPECT_FALSE(f.update(0.1, 0.26));
  EXPECT_TRUE(f.update(0.2, 0.249));
  EXPECT_TRUE(f.update(0.3, 0.40));  // latched
  EXPECT_DOUBLE_EQ(f.fallTime(), 0.2);
  EXPECT_DOUBLE_EQ(f.minimumHeight(), 0.249);
  f.reset();
  EXPECT_FALSE(f.fallen());
}

}  // namespace
}  // namespace rmpwbc::sim
