#include "sim_host/experiments/self_collision/mc_collision_metrics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace rmpwbc::sim::mc {

CollisionMetrics::CollisionMetrics(int pairs, double physics_step)
    : step_(physics_step), min_clearance_(std::numeric_limits<double>::infinity()) {
  if (pairs < 0 || !(physics_step > 0.0)) throw std::invalid_argument("metrics: pairs >= 0, physics step > 0");
  colliding_.assign(static_cast<std::size_t>(pairs), 0);
  instances_.assign(static_cast<std::size_t>(pairs), 0);
  steps_per_pair_.assign(static_cast<std::size_t>(pairs), 0);
}

void CollisionMetrics::addStep(std::span<const double> clearance, std::vector<int>* began) {
  if (began != nullptr) began->clear();
  const std::size_t n = std::min(clearance.size(), colliding_.size());
  bool any = false;
  for (std::size_t p = 0; p < n; ++p) {
    const double c = clearance[p];
    min_clearance_ = std::min(min_clearance_, c);
    const bool now = c < 0.0;
    if (now) {
      any = true;
      ++steps_per_pair_[p];
      if (!colliding_[p]) {
        ++instances_[p];
        if (began != nullptr) began->push_back(static_cast<int>(p));
      }
    }
    colliding_[p] = now ? 1 : 0;
  }
  if (any) ++steps_in_collision_;
  ++steps_;
}

void CollisionMetrics::addTick(std::span<const double> foot_errors, bool controller_saturated, bool motor_limited) {
  const std::size_t n = std::min<std::size_t>(foot_errors.size(), kMetricFeet);
  double tick_error = 0.0;
  for (std::size_t f = 0; f < n; ++f) {
    error_sum_[f] += foot_errors[f];
    error_max_[f] = std::max(error_max_[f], foot_errors[f]);
    tick_error += foot_errors[f] / kMetricFeet;
  }
  tick_error_sum_ += tick_error;
  ++ticks_;
  if (controller_saturated) ++saturation_ticks_;
  if (motor_limited) ++motor_limited_ticks_;
}

CollisionMetricsResult CollisionMetrics::result() const {
  CollisionMetricsResult r;
  r.instances_per_pair = instances_;
  for (std::int64_t i : instances_) r.collision_instances += i;
  r.steps_in_collision = steps_in_collision_;
  r.time_in_collision = static_cast<double>(steps_in_collision_) * step_;
  for (std::int64_t s : steps_per_pair_) {
    r.time_in_collision_per_pair.push_back(static_cast<double>(s) * step_);
    r.pair_time_in_collision += static_cast<double>(s) * step_;
  }
  r.min_clearance = min_clearance_;
  r.max_penetration = steps_ > 0 ? std::max(0.0, -min_clearance_) : 0.0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(kMetricFeet); ++f) {
    r.mean_tracking_error_per_foot[f] = ticks_ > 0 ? error_sum_[f] / static_cast<double>(ticks_) : 0.0;
    r.max_tracking_error_per_foot[f] = error_max_[f];
    r.max_tracking_error = std::max(r.max_tracking_error, error_max_[f]);
  }
  // The mean over feet of the per-foot means, summed tick by tick (the original sweep's order of additions).
  r.mean_tracking_error = ticks_ > 0 ? tick_error_sum_ / static_cast<double>(ticks_) : 0.0;
  r.ticks = ticks_;
  r.saturation_ticks = saturation_ticks_;
  r.motor_limited_ticks = motor_limited_ticks_;
  return r;
}

}  // namespace rmpwbc::sim::mc
