// ZYX (yaw, pitch, roll) Euler angles of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll): what the estimator
// reports and the planner and the safety supervisor read. Pitch is clamped into asin's domain against rounding.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace rmpwbc::estimation {

// Returns (yaw, pitch, roll).
inline Eigen::Vector3d eulerZyx(const Eigen::Matrix3d& R) {
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {yaw, pitch, roll};
}

}  // namespace rmpwbc::estimation
