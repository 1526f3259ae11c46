// Capsule distance: sign, radii, witness/surface points, normal, and brute force on random capsules.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/geometry/capsule_distance.hpp"
#include "test/geometry/random_segments.hpp"

namespace {

using rmpwbc::geometry::Capsule;
using rmpwbc::geometry::capsuleDistance;
using Eigen::Vector3d;

TEST(CapsuleDistance, BruteForceSignedDistanceNormalAndSurfacePoints) {
  const std::uint64_t seed = 77;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radius(0.0, 0.05);
  for (int trial = 0; trial < 10000; ++trial) {
    const auto sp = rmpwbc::test::randomSegmentPair(rng);
    const Capsule a{sp.p0, sp.p1, radius(rng)};
    const Capsule b{sp.q0, sp.q1, radius(rng)};
    const auto cd = capsuleDistance(a, b);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial << " kind " << sp.kind);
    // Brute force over a grid of axis points: 301 x 301 on the first 300 pairs, 61 x 61 afterwards (keeps the
    // test fast). The grid minimum is an upper bound, and within the grid's resolution of the true distance.
    const int n = trial < 300 ? 300 : 60;
    double best = 1e9;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Vector3d x = a.p0 + (static_cast<double>(i) / n) * (a.p1 - a.p0);
        const Vector3d y = b.p0 + (static_cast<double>(j) / n) * (b.p1 - b.p0);
        best = std::fmin(best, (x - y).norm());
      }
    }
    const double resolution = ((a.p1 - a.p0).norm() + (b.p1 - b.p0).norm()) / n;
    ASSERT_LE(cd.segment_distance, best + 1e-12 + 1e-7 * resolution * n);  // parallel-branch bound
    ASSERT_GE(cd.segment_distance, best - resolution);
    ASSERT_NEAR(cd.distance, cd.segment_distance - a.radius - b.radius, 1e-15);
    ASSERT_NEAR(cd.normal.norm(), 1.0, 1e-12);
    if (!cd.normal_is_fallback) {
      ASSERT_LT((cd.axis_a - cd.axis_b - cd.segment_distance * cd.normal).norm(), 1e-12);
      // Surface points are on each capsule's surface and `distance` apart along the normal.
      ASSERT_NEAR((cd.surface_a - cd.surface_b).dot(cd.normal), cd.distance, 1e-12);
    }
    ASSERT_NEAR((cd.surface_a - cd.axis_a).norm(), a.radius, 1e-12);
    ASSERT_NEAR((cd.surface_b - cd.axis_b).norm(), b.radius, 1e-12);
  }
}

TEST(CapsuleDistance, NormalPointsFromBToAAndOverlapIsNegative) {
  const Capsule a{{0, 0, 0.1}, {1, 0, 0.1}, 0.02};
  const Capsule b{{0.5, -1, 0}, {0.5, 1, 0}, 0.03};
  const auto cd = capsuleDistance(a, b);
  EXPECT_NEAR(cd.distance, 0.05, 1e-15);
  EXPECT_LT((cd.normal - Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((cd.surface_a - Vector3d(0.5, 0, 0.08)).norm(), 1e-15);
  EXPECT_LT((cd.surface_b - Vector3d(0.5, 0, 0.03)).norm(), 1e-15);
  const Capsule c{{0, 0, 0.04}, {1, 0, 0.04}, 0.02};
  EXPECT_NEAR(capsuleDistance(c, b).distance, -0.01, 1e-15);
}

TEST(CapsuleDistance, CrossingAxesUseTheCommonPerpendicularAsFallbackNormal) {
  const Capsule a{{-1, 0, 0}, {1, 0, 0}, 0.01};
  const Capsule b{{0, -1, 0}, {0, 1, 0}, 0.01};
  const auto cd = capsuleDistance(a, b);
  EXPECT_TRUE(cd.normal_is_fallback);
  EXPECT_NEAR(std::abs(cd.normal.z()), 1.0, 1e-15);
  EXPECT_NEAR(cd.distance, -0.02, 1e-15);
  // Coincident parallel axes and coincident points also give a unit normal.
  EXPECT_NEAR(capsuleDistance(a, a).normal.norm(), 1.0, 1e-15);
  const Capsule p{{0, 0, 0}, {0, 0, 0}, 0.0};
  EXPECT_NEAR(capsuleDistance(p, p).normal.norm(), 1.0, 1e-15);
}

}  // namespace
