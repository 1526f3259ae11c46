// What a Mini Cheetah self-collision run is scored by, accumulated step by step from the pairs' clearances and
// tick by tick from the feet's tracking errors and the controller's status. A separate class (not inside the
// scenario loop) so that every definition can be checked against hand-computed values on a synthetic trace
// (test_mc_collision_metrics.cpp).
//
// Definitions (also written into every output):
//   collision instance  one contiguous interval of physics steps during which one pair overlaps (clearance < 0);
//                       two pairs overlapping at once are two instances. Saturates at one per pair per approach,
//                       whatever the depth or duration: hence the next three.
//   time in collision   (number of physics steps after which at least one pair overlaps) x step; a step is
//                       counted once however many pairs overlap.
//   pair-time           the same summed over pairs (s): two pairs overlapping for 1 ms count 2 ms.
//   deepest penetration max over steps and pairs of -clearance (m), 0 if never negative.
//   tracking error      |p_des - p| per foot at each control tick; mean and max per foot and over the feet.
//   saturation ticks    control ticks on which the controller clamped at least one joint torque to its effort
//                       limit; motor-limited ticks: on at least one physics step of which the motor's torque-speed
//                       envelope cut a commanded torque.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace rmpwbc::sim::mc {

inline constexpr int kMetricFeet = 4;

struct CollisionMetricsResult {
  std::int64_t collision_instances = 0;
  std::vector<std::int64_t> instances_per_pair;
  std::int64_t steps_in_collision = 0;
  double time_in_collision = 0.0;   // s
  double pair_time_in_collision = 0.0;  // s, summed over pairs
  std::vector<double> time_in_collision_per_pair;  // s
  double max_penetration = 0.0;     // m, >= 0
  double min_clearance = 0.0;       // m, over the run (+inf if no step)
  std::array<double, kMetricFeet> mean_tracking_error_per_foot{};  // m
  std::array<double, kMetricFeet> max_tracking_error_per_foot{};   // m
  double mean_tracking_error = 0.0;  // m, over ticks and feet
  double max_tracking_error = 0.0;   // m, over ticks and feet
  std::int64_t ticks = 0;
  std::int64_t saturation_ticks = 0;
  std::int64_t motor_limited_ticks = 0;
};

class CollisionMetrics {
 public:
  CollisionMetrics(int pairs, double physics_step);

  // After a physics step: every pair's clearance (m, negative = overlap). Returns the pairs that began an
  // overlap on this step through `began` (cleared first; may be null).
  void addStep(std::span<const double> clearance, std::vector<int>* began = nullptr);
  // At a control tick: the feet's tracking errors (m) and whether the controller clamped / the motor cut.
  void addTick(std::span<const double> foot_errors, bool controller_saturated, bool motor_limited);

  [[nodiscard]] CollisionMetricsResult result() const;

 private:
  double step_;
  std::vector<char> colliding_;
  std::vector<std::int64_t> instances_;
  std::vector<std::int64_t> steps_per_pair_;
  std::int64_t steps_in_collision_ = 0;
  std::int64_t steps_ = 0;
  double min_clearance_;
  std::array<double, kMetricFeet> error_sum_{};
  std::array<double, kMetricFeet> error_max_{};
  double tick_error_sum_ = 0.0;
  std::int64_t ticks_ = 0;
  std::int64_t saturation_ticks_ = 0;
  std::int64_t motor_limited_ticks_ = 0;
};

}  // namespace rmpwbc::sim::mc
