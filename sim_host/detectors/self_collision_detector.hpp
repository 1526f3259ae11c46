// Counts self-collisions between the robot's capsules: a collision is a pair whose segments come closer than
// the sum of the radii. Checked on every physics step from the bodies' poses (the physics itself has no
// robot-robot contacts: the point is to measure what the controller's collision avoidance achieves, not to let
// the legs bounce off each other).
//
// Pairs: every two capsules on different bodies that are not parent and child (those touch at their joint by
// construction), unless a pair list is given. An event is recorded when a pair enters collision (rising edge):
// time, pair, the capsules' names and, while it lasts, the deepest penetration. Fixed-size event log
// (kMaxEvents); the counters keep counting past it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "firmware/model/robot_description.hpp"

namespace rmpwbc::sim {

struct SelfCollisionEvent {
  double time = 0.0;            // s, when the pair entered collision
  int capsule_a = -1;           // indices into the description's capsules
  int capsule_b = -1;
  const char* name_a = "";
  const char* name_b = "";
  double max_penetration = 0.0; // m, deepest overlap of the radii during the event
  double end_time = -1.0;       // s, when it left collision; negative while ongoing
};

class SelfCollisionDetector {
 public:
  static constexpr int kMaxEvents = 256;

  // Start-up: derives the pair list (or takes `pairs`, each a pair of capsule indices).
  explicit SelfCollisionDetector(std::span<const model::BodyDescription> bodies,
                                 std::span<const model::CapsuleDescription> capsules,
                                 std::span<const std::pair<int, int>> pairs = {});

  void reset();
  // One check from the bodies' frame poses (origin in world, rotation body to world), indexed like the
  // description's bodies. Returns true if any pair is in collision now. No allocation.
  bool update(double time, std::span<const Eigen::Vector3d> origins, std::span<const Eigen::Matrix3d> rotations);

  [[nodiscard]] std::uint64_t eventCount() const { return event_count_; }        // collisions begun
  [[nodiscard]] std::uint64_t stepsInCollision() const { return steps_in_collision_; }
  [[nodiscard]] bool inCollision() const { return in_collision_now_; }
  [[nodiscard]] double minimumClearance() const { return minimum_clearance_; }   // m, over the run
  [[nodiscard]] double clearance(int pair) const { return clearance_[static_cast<std::size_t>(pair)]; }
  [[nodiscard]] int numPairs() const { return static_cast<int>(pairs_.size()); }
  [[nodiscard]] std::pair<int, int> pair(int k) const { return pairs_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] int storedEvents() const { return stored_events_; }
  [[nodiscard]] const SelfCollisionEvent& event(int k) const { return events_[static_cast<std::size_t>(k)]; }

 private:
  std::vector<model::CapsuleDescription> capsules_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<bool> colliding_;
  std::vector<int> open_event_;   // index of the ongoing event of each pair, -1 if none stored
  std::vector<double> clearance_;
  std::array<SelfCollisionEvent, kMaxEvents> events_{};
  int stored_events_ = 0;
  std::uint64_t event_count_ = 0;
  std::uint64_t steps_in_collision_ = 0;
  bool in_collision_now_ = false;
  double minimum_clearance_ = 0.0;
};

}  // namespace rmpwbc::sim
