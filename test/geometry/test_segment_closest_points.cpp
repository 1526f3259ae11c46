// Segment-segment closest points against independent references: dense sampling and a convex 1-D search.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "firmware/geometry/segment_closest_points.hpp"
#include "test/geometry/random_segments.hpp"

namespace {

using rmpwbc::geometry::closestPointsBetweenSegments;
using Eigen::Vector3d;

// Exact distance from a point to a segment (independent of the code under test: projection and clamp).
double pointSegmentDistance(const Vector3d& x, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? (x - a).dot(d) / dd : 0.0;
  t = std::fmin(1.0, std::fmax(0.0, t));
  return (a + t * d - x).norm();
}

// Brute force: sample A at 2001 points (each against B exactly) and B at 2001 points against A.
double sampledDistance(const rmpwbc::test::SegmentPair& sp) {
  double best = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 2000;
  for (int i = 0; i <= kSamples; ++i) {
    const double s = static_cast<double>(i) / kSamples;
    best = std::fmin(best, pointSegmentDistance(sp.p0 + s * (sp.p1 - sp.p0), sp.q0, sp.q1));
    best = std::fmin(best, pointSegmentDistance(sp.q0 + s * (sp.q1 - sp.q0), sp.p0, sp.p1));
  }
  return best;
}

// The distance from A(s) to B is convex in s: golden-section search gives the true minimum to ~1e-12.
double goldenSectionDistance(const rmpwbc::test::SegmentPair& sp) {
  auto f = [&](double s) { return pointSegmentDistance(sp.p0 + s * (sp.p1 - sp.p0), sp.q0, sp.q1); };
  double lo = 0.0, hi = 1.0;
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
    if (f(m1) < f(m2)) hi = m2; else lo = m1;
  }
  return std::fmin(f(0.5 * (lo + hi)), std::fmin(f(0.0), f(1.0)));
}

TEST(SegmentClosestPoints, AgreesWithBruteForceOnTenThousandRandomPairsIncludingDegenerate) {
  const std::uint64_t seed = 20261213;
  std::mt19937_64 rng(seed);
  int kind_count[10] = {};
  for (int trial = 0; trial < 10000; ++trial) {
    const auto sp = rmpwbc::test::randomSegmentPair(rng);
    ++kind_count[sp.kind];
    const auto cp = closestPointsBetweenSegments(sp.p0, sp.p1, sp.q0, sp.q1);
    const double d = std::sqrt(cp.distance_squared);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial << " kind " << sp.kind);
    // Witness points lie on the segments at the reported parameters and realise the reported distance.
    ASSERT_GE(cp.s, 0.0);
    ASSERT_LE(cp.s, 1.0);
    ASSERT_GE(cp.t, 0.0);
    ASSERT_LE(cp.t, 1.0);
    ASSERT_LT((cp.point_a - (sp.p0 + cp.s * (sp.p1 - sp.p0))).norm(), 1e-12);
    ASSERT_LT((cp.point_b - (sp.q0 + cp.t * (sp.q1 - sp.q0))).norm(), 1e-12);
    ASSERT_NEAR(d, (cp.point_a - cp.point_b).norm(), 1e-12);
    // Never larger than any sampled pair; never smaller than the true minimum.
    const double sampled = sampledDistance(sp);
    // In the parallel branch the documented bound: angle (< 1e-7 rad) times the summed lengths.
    const double slack = 1e-12 + (cp.parallel ? 1e-7 * ((sp.p1 - sp.p0).norm() + (sp.q1 - sp.q0).norm()) : 0.0);
    ASSERT_LE(d, sampled + slack);
    ASSERT_NEAR(d, goldenSectionDistance(sp), 1e-9 + slack);
  }
  for (int k = 0; k < 10; ++k) EXPECT_GT(kind_count[k], 500) << "kind " << k;
}

TEST(SegmentClosestPoints, HandCheckedCases) {
  // Crossing at right angles, 1 apart in z.
  auto cp = closestPointsBetweenSegments({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1});
  EXPECT_NEAR(cp.distance_squared, 1.0, 1e-15);
  EXPECT_NEAR(cp.s, 0.5, 1e-15);
  EXPECT_NEAR(cp.t, 0.5, 1e-15);
  // Parallel, overlapping on s in [0.5, 1]: witness in the middle of the overlap.
  cp = closestPointsBetweenSegments({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {1.5, 1, 0});
  EXPECT_TRUE(cp.parallel);
  EXPECT_NEAR(cp.distance_squared, 1.0, 1e-15);
  EXPECT_NEAR(cp.s, 0.75, 1e-15);
  EXPECT_NEAR(cp.t, 0.25, 1e-15);
  // Parallel, anti-aligned, disjoint along the axis: end point to end point.
  cp = closestPointsBetweenSegments({0, 0, 0}, {1, 0, 0}, {3, 1, 0}, {2, 1, 0});
  EXPECT_NEAR(cp.distance_squared, 2.0, 1e-15);
  EXPECT_NEAR(cp.s, 1.0, 1e-15);
  EXPECT_NEAR(cp.t, 1.0, 1e-15);
  // Point against point, point against segment interior.
  cp = closestPointsBetweenSegments({1, 2, 3}, {1, 2, 3}, {1, 2, 5}, {1, 2, 5});
  EXPECT_TRUE(cp.degenerate);
  EXPECT_NEAR(cp.distance_squared, 4.0, 1e-15);
  cp = closestPointsBetweenSegments({0, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0});
  EXPECT_NEAR(cp.distance_squared, 1.0, 1e-15);
  EXPECT_NEAR(cp.t, 0.5, 1e-15);
  // Intersecting: zero distance at the crossing.
  cp = closestPointsBetweenSegments({0, 0, 0}, {2, 2, 0}, {0, 2, 0}, {2, 0, 0});
  EXPECT_NEAR(cp.distance_squared, 0.0, 1e-15);
  EXPECT_LT((cp.point_a - Vector3d(1, 1, 0)).norm(), 1e-12);
}

}  // namespace
