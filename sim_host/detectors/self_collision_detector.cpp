#include "sim_host/detectors/self_collision_detector.hpp"

#include <limits>
#include <stdexcept>

#include "sim_host/detectors/segment_distance.hpp"

namespace rmpwbc::sim {
namespace {
Eigen::Vector3d toVector(const model::Vec3& v) { return {v[0], v[1], v[2]}; }
}  // namespace

SelfCollisionDetector::SelfCollisionDetector(std::span<const model::BodyDescription> bodies,
                                             std::span<const model::CapsuleDescription> capsules,
                                             std::span<const std::pair<int, int>> pairs)
    : capsules_(capsules.begin(), capsules.end()) {
  const int nc = static_cast<int>(capsules_.size());
  const int nb = static_cast<int>(bodies.size());
  for (const auto& c : capsules_) {
    if (c.body < 0 || c.body >= nb) throw std::invalid_argument("capsule body index out of range");
  }
  if (!pairs.empty()) {
    for (const auto& p : pairs) {
      if (p.first < 0 || p.first >= nc || p.second < 0 || p.second >= nc || p.first == p.second) {
        throw std::invalid_argument("self-collision pair index out of range");
      }
      pairs_.push_back(p);
    }
  } else {
    for (int a = 0; a < nc; ++a) {
      for (int b = a + 1; b < nc; ++b) {
        const int ba = capsules_[a].body;
        const int bb = capsules_[b].body;
        const bool adjacent = ba == bb || bodies[ba].parent == bb || bodies[bb].parent == ba;
        if (!adjacent) pairs_.emplace_back(a, b);
      }
    }
  }
  colliding_.assign(pairs_.size(), false);
  open_event_.assign(pairs_.size(), -1);
  clearance_.assign(pairs_.size(), std::numeric_limits<double>::infinity());
  reset();
}

void SelfCollisionDetector::reset() {
  std::fill(colliding_.begin(), colliding_.end(), false);
  std::fill(open_event_.begin(), open_event_.end(), -1);
  std::fill(clearance_.begin(), clearance_.end(), std::numeric_limits<double>::infinity());
  stored_events_ = 0;
  event_count_ = 0;
  steps_in_collision_ = 0;
  in_collision_now_ = false;
  minimum_clearance_ = std::numeric_limits<double>::infinity();
}

bool SelfCollisionDetector::update(double time, std::span<const Eigen::Vector3d> origins,
                                   std::span<const Eigen::Matrix3d> rotations) {
  in_collision_now_ = false;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& ca = capsules_[static_cast<std::size_t>(pairs_[k].first)];
    const auto& cb = capsules_[static_cast<std::size_t>(pairs_[k].second)];
    const auto ia = static_cast<std::size_t>(ca.body);
    const auto ib = static_cast<std::size_t>(cb.body);
    const Eigen::Vector3d a0 = origins[ia] + rotations[ia] * toVector(ca.p0);
    const Eigen::Vector3d a1 = origins[ia] + rotations[ia] * toVector(ca.p1);
    const Eigen::Vector3d b0 = origins[ib] + rotations[ib] * toVector(cb.p0);
    const Eigen::Vector3d b1 = origins[ib] + rotations[ib] * toVector(cb.p1);
    const double clearance = closestPointsOfSegments(a0, a1, b0, b1).distance - ca.radius - cb.radius;
    clearance_[k] = clearance;
    minimum_clearance_ = std::min(minimum_clearance_, clearance);
    const bool now = clearance < 0.0;
    if (now) {
      in_collision_now_ = true;
      if (!colliding_[k]) {
        ++event_count_;
        if (stored_events_ < kMaxEvents) {
          SelfCollisionEvent& e = events_[static_cast<std::size_t>(stored_events_)];
          e = SelfCollisionEvent{time, pairs_[k].first, pairs_[k].second, ca.name, cb.name, -clearance, -1.0};
          open_event_[k] = stored_events_++;
        }
      } else if (open_event_[k] >= 0) {
        auto& e = events_[static_cast<std::size_t>(open_event_[k])];
        e.max_penetration = std::max(e.max_penetration, -clearance);
      }
    } else if (colliding_[k]) {
      if (open_event_[k] >= 0) events_[static_cast<std::size_t>(open_event_[k])].end_time = time;
      open_event_[k] = -1;
    }
    colliding_[k] = now;
  }
  if (in_collision_now_) ++steps_in_collision_;
  return in_collision_now_;
}

}  // namespace rmpwbc::sim
