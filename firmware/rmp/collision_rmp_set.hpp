// A fixed-capacity set of capsule-pair collision RMPs (one per pair) pulled back into a configuration-space RMP.
//
// kMaxPairs is the compile-time capacity; `active_count` (runtime, <= kMaxPairs) says how many of the leading
// entries are in use this tick. Each entry holds the pair's distance task state (filled by the caller from the
// geometry and the robot's point Jacobians, see evaluateDistanceTaskMap) and, after evaluate(), the RMP value.
#pragma once

#include <Eigen/Core>
#include <array>

#include "firmware/rmp/collision_rmp.hpp"
#include "firmware/rmp/distance_task_map.hpp"
#include "firmware/rmp/rmp.hpp"

namespace rmpwbc::rmp {

template <int kNv, int kMaxPairs>
class CollisionRmpSet {
 public:
  static_assert(kMaxPairs >= 1, "at least one pair of storage");
  struct Entry {
    DistanceTaskState<kNv> task;
    CollisionRmpValue rmp;
  };

  void clear() { active_count_ = 0; }
  // Reserves the next entry and returns it for the caller to fill; nullptr when full (no allocation, no throw).
  Entry* add() { return active_count_ < kMaxPairs ? &entries_[static_cast<std::size_t>(active_count_++)] : nullptr; }
  [[nodiscard]] int activeCount() const { return active_count_; }
  [[nodiscard]] const Entry& entry(int i) const { return entries_[static_cast<std::size_t>(i)]; }
  Entry& entry(int i) { return entries_[static_cast<std::size_t>(i)]; }

  // Evaluates every active pair's policy and metric and adds its pullback to `root`.
  // Pairs whose metric is zero (beyond r, or separating fast) are skipped: they contribute nothing.
  void evaluateAndPullback(const CollisionRmpParams& params, NaturalRmp<kNv>& root) {
    for (int i = 0; i < active_count_; ++i) {
      Entry& e = entries_[static_cast<std::size_t>(i)];
      e.rmp = evaluateCollisionRmp(e.task.x, e.task.xd, params);
      if (e.rmp.metric <= 0.0) continue;
      NaturalRmp<1> leaf;
      leaf.f(0) = e.rmp.force;
      leaf.M(0, 0) = e.rmp.metric;
      const Eigen::Matrix<double, 1, 1> jdot_qdot = Eigen::Matrix<double, 1, 1>::Constant(e.task.jdot_qdot);
      pullbackAdd(leaf, e.task.J, jdot_qdot, root);
    }
  }

 private:
  std::array<Entry, static_cast<std::size_t>(kMaxPairs)> entries_{};
  int active_count_ = 0;
};

}  // namespace rmpwbc::rmp
