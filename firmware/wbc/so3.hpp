// Rotation logarithm for the orientation task.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace rmpwbc::wbc {

// log: SO(3) -> rotation vector (axis * angle, angle in [0, pi]), through the unit quaternion: well conditioned
// at small angles (no 1/sin) and near pi (the quaternion's vector part is then large).
inline Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation
  const double n = q.vec().norm();
  if (n < 1e-12) return 2.0 * q.vec();  // angle ~ 2 n, first order
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

}  // namespace rmpwbc::wbc
