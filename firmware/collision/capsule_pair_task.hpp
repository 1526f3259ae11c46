// The 1-D signed-distance task of one pair of the robot's capsules (indices into Robot::kDescription.capsules):
// distance, rate, Jacobian and curvature at the witness points, from the model data of the current state.
//
// The same quantities the whole-body controller's collision RMPs are built from (rmp/distance_task_map.hpp): the
// APF and CBF alternatives use them too, so all three methods see one geometry. Needs Robot::updateKinematics for
// the current state. No allocation.
#pragma once

#include <Eigen/Core>

#include "firmware/geometry/capsule_distance.hpp"
#include "firmware/rmp/distance_task_map.hpp"

namespace rmpwbc::collision {

// Capsule `index` of the robot in world coordinates.
template <class Robot>
geometry::Capsule worldCapsule(const typename Robot::Data& d, int index) {
  const auto& c = Robot::kDescription.capsules[static_cast<std::size_t>(index)];
  const auto b = static_cast<std::size_t>(c.body);
  const Eigen::Vector3d p0(c.p0[0], c.p0[1], c.p0[2]);
  const Eigen::Vector3d p1(c.p1[0], c.p1[1], c.p1[2]);
  return {d.body_position[b] + d.body_rotation[b] * p0, d.body_position[b] + d.body_rotation[b] * p1, c.radius};
}

// The distance task (`task`) of capsules a and b whose geometry `cd` (witness points, normal) is known.
template <class Robot>
void evaluateCapsulePairTaskAt(const typename Robot::Data& d, int capsule_a, int capsule_b, bool include_normal_rate,
                               const geometry::CapsuleDistance& cd, rmp::DistanceTaskState<Robot::kNv>& task) {
  const int body_a = Robot::kDescription.capsules[static_cast<std::size_t>(capsule_a)].body;
  const int body_b = Robot::kDescription.capsules[static_cast<std::size_t>(capsule_b)].body;
  typename Robot::PointJacobian Ja;
  typename Robot::PointJacobian Jb;
  Eigen::Vector3d aa;
  Eigen::Vector3d ab;
  Robot::pointJacobian(d, body_a, cd.axis_a, Ja);
  Robot::pointJacobian(d, body_b, cd.axis_b, Jb);
  Robot::pointJdotQdot(d, body_a, cd.axis_a, aa);
  Robot::pointJdotQdot(d, body_b, cd.axis_b, ab);
  rmp::evaluateDistanceTaskMap<Robot::kNv>(cd, Ja, Jb, aa, ab, d.v, include_normal_rate, task);
}

// Geometry (`cd`, with witness points and normal) and the distance task (`task`) of capsules a and b.
template <class Robot>
void evaluateCapsulePairTask(const typename Robot::Data& d, int capsule_a, int capsule_b, bool include_normal_rate,
                             geometry::CapsuleDistance& cd, rmp::DistanceTaskState<Robot::kNv>& task) {
  cd = geometry::capsuleDistance(worldCapsule<Robot>(d, capsule_a), worldCapsule<Robot>(d, capsule_b));
  evaluateCapsulePairTaskAt<Robot>(d, capsule_a, capsule_b, include_normal_rate, cd, task);
}

}  // namespace rmpwbc::collision
