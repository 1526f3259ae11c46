// The self-collision experiment's metrics against values computed by hand on a synthetic trace: collision
// instances (contiguous overlap intervals per pair), time in collision (steps with any overlap), pair-time,
// deepest penetration, per-foot mean and max tracking error, saturation ticks.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_metrics.hpp"

namespace rmpwbc::sim::mc {
namespace {

TEST(McCollisionMetrics, IntervalsOfASyntheticDistanceTrace) {
  constexpr double kStep = 0.00025;
  CollisionMetrics m(2, kStep);
  // Step:            0      1       2       3       4        5
  // pair 0:        +10   -1      -2      +3      -0.5     +20   mm   overlaps on steps 1, 2 and 4: two intervals
  // pair 1:        +20   +10     -4      -1      +5       +5    mm   overlaps on steps 2 and 3: one interval
  const std::vector<std::array<double, 2>> trace = {
      {0.010, 0.020}, {-0.001, 0.010}, {-0.002, -0.004}, {0.003, -0.001}, {-0.0005, 0.005}, {0.020, 0.005}};
  const std::vector<std::vector<int>> began_expected = {{}, {0}, {1}, {}, {0}, {}};
  std::vector<int> began;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    m.addStep(trace[k], &began);
    EXPECT_EQ(began, began_expected[k]) << "step " << k;
  }
  const CollisionMetricsResult r = m.result();
  EXPECT_EQ(r.collision_instances, 3);
  EXPECT_EQ(r.instances_per_pair, (std::vector<std::int64_t>{2, 1}));
  EXPECT_EQ(r.steps_in_collision, 4);                       // steps 1, 2, 3, 4 (step 2 once, with both pairs)
  EXPECT_DOUBLE_EQ(r.time_in_collision, 4 * kStep);         // 1.0 ms
  EXPECT_DOUBLE_EQ(r.pair_time_in_collision, 5 * kStep);    // 3 + 2 pair-steps
  EXPECT_DOUBLE_EQ(r.time_in_collision_per_pair[0], 3 * kStep);
  EXPECT_DOUBLE_EQ(r.time_in_collision_per_pair[1], 2 * kStep);
  EXPECT_DOUBLE_EQ(r.max_penetration, 0.004);
  EXPECT_DOUBLE_EQ(r.min_clearance, -0.004);
}

TEST(McCollisionMetrics, EachOverlapIntervalIsOneInstanceWhateverItsLengthOrDepth) {
  CollisionMetrics whole(1, 0.001);
  for (int k = 0; k < 50; ++k) whole.addStep(std::array<double, 1>{-0.01}, nullptr);
  EXPECT_EQ(whole.result().collision_instances, 1);
  EXPECT_DOUBLE_EQ(whole.result().time_in_collision, 0.05);
  CollisionMetrics m(1, 0.001);
  for (int k = 0; k < 100; ++k) m.addStep(std::array<double, 1>{-0.001 * (k % 7)}, nullptr);
  // k % 7 == 0 is clearance 0: not an overlap (clearance < 0 is), so the run has 15 intervals (k = 1..6, 8..13, ...)
  const CollisionMetricsResult r = m.result();
  EXPECT_EQ(r.collision_instances, 15);
  EXPECT_EQ(r.steps_in_collision, 100 - 15);
  EXPECT_DOUBLE_EQ(r.max_penetration, 0.006);
}

TEST(McCollisionMetrics, TrackingErrorPerFootAndSaturationTicks) {
  CollisionMetrics m(0, 0.00025);
  m.addTick(std::array<double, 4>{0.001, 0.002, 0.003, 0.004}, true, false);
  m.addTick(std::array<double, 4>{0.003, 0.002, 0.001, 0.000}, false, true);
  m.addTick(std::array<double, 4>{0.002, 0.002, 0.002, 0.002}, true, true);
  const CollisionMetricsResult r = m.result();
  EXPECT_EQ(r.ticks, 3);
  for (std::size_t f = 0; f < 4; ++f) EXPECT_NEAR(r.mean_tracking_error_per_foot[f], 0.002, 1e-15) << "foot " << f;
  EXPECT_EQ(r.max_tracking_error_per_foot, (std::array<double, 4>{0.003, 0.002, 0.003, 0.004}));
  EXPECT_NEAR(r.mean_tracking_error, 0.002, 1e-15);
  EXPECT_DOUBLE_EQ(r.max_tracking_error, 0.004);
  EXPECT_EQ(r.saturation_ticks, 2);
  EXPECT_EQ(r.motor_limited_ticks, 2);
  EXPECT_EQ(r.collision_instances, 0);
  EXPECT_EQ(r.max_penetration, 0.0);
}

TEST(McCollisionMetrics, BadSizesAreRefused) {
  EXPECT_THROW(CollisionMetrics(-1, 0.001), std::invalid_argument);
  EXPECT_THROW(CollisionMetrics(2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rmpwbc::sim::mc
