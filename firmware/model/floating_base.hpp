// Configuration-manifold operations for a floating-base robot: q = (p_W (3), quaternion xyzw (4), joints),
// v = (base linear velocity in the base frame (3), base angular velocity in the base frame (3), joint rates).
//
// integrate() follows the exact flow of a constant body twist (the SE(3) exponential), so q (+) v dt is the
// configuration reached after moving with velocity v for dt; difference() is its inverse (the SE(3) logarithm):
// integrate(q0, difference(q0, q1), 1) == q1. Fixed-size, no allocation, no throw: tick-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace rmpwbc::model {

namespace detail {
inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}
}  // namespace detail

// Quaternion (x, y, z, w) of exp([phi]x).
inline Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double k = 0.0, w = 0.0;  // sin(t/2)/t, cos(t/2)
  if (t < 1e-4) {
    k = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
    w = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
  } else {
    k = std::sin(0.5 * t) / t;
    w = std::cos(0.5 * t);
  }
  return Eigen::Quaterniond(w, k * phi.x(), k * phi.y(), k * phi.z());
}

// phi with exp([phi]x) = rotation of the unit quaternion `q`, |phi| <= pi.
inline Eigen::Vector3d quaternionLog(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  const double t = 2.0 * std::atan2(n, q.w());
  double k = 0.0;  // t / n
  if (n < 1e-8) {
    k = 2.0 / q.w() * (1.0 - n * n / (3.0 * q.w() * q.w()));
  } else {
    k = t / n;
  }
  return k * q.vec();
}

// V(phi) = I + (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2, the left Jacobian of SO(3).
inline Eigen::Matrix3d so3LeftJacobian(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  double b = 0.0, c = 0.0;
  if (t2 < 1e-6) {
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    const double t = std::sqrt(t2);
    b = (1.0 - std::cos(t)) / t2;
    c = (t - std::sin(t)) / (t2 * t);
  }
  const Eigen::Matrix3d s = detail::skew(phi);
  return Eigen::Matrix3d::Identity() + b * s + c * s * s;
}

inline Eigen::Matrix3d so3LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  double e = 0.0;
  if (t2 < 1e-6) {
    e = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double t = std::sqrt(t2);
    e = (1.0 - t * std::sin(t) / (2.0 * (1.0 - std::cos(t)))) / t2;
  }
  const Eigen::Matrix3d s = detail::skew(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * s + e * s * s;
}

template <class QIn, class VIn, class QOut>
inline void integrateFloatingBase(const QIn& q, const VIn& v, double dt, QOut& q_out) {
  const Eigen::Quaterniond quat = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized();
  const Eigen::Vector3d phi = dt * v.template segment<3>(3);
  const Eigen::Vector3d rho = dt * v.template head<3>();
  const Eigen::Vector3d p = q.template head<3>() + quat.toRotationMatrix() * (so3LeftJacobian(phi) * rho);
  const Eigen::Quaterniond quat_out = (quat * quaternionExp(phi)).normalized();
  q_out.template head<3>() = p;
  q_out.template segment<4>(3) = quat_out.coeffs();
  const int n = static_cast<int>(q.size()) - 7;
  q_out.tail(n) = q.tail(n) + dt * v.tail(n);
}

template <class QIn, class VOut>
inline void differenceFloatingBase(const QIn& q0, const QIn& q1, VOut& v_out) {
  const Eigen::Quaterniond a = Eigen::Quaterniond(q0[6], q0[3], q0[4], q0[5]).normalized();
  const Eigen::Quaterniond b = Eigen::Quaterniond(q1[6], q1[3], q1[4], q1[5]).normalized();
  const Eigen::Vector3d phi = quaternionLog(a.conjugate() * b);
  const Eigen::Vector3d dp = a.toRotationMatrix().transpose() * (q1.template head<3>() - q0.template head<3>());
  v_out.template head<3>() = so3LeftJacobianInverse(phi) * dp;
  v_out.template segment<3>(3) = phi;
  const int n = static_cast<int>(q0.size()) - 7;
  v_out.tail(n) = q1.tail(n) - q0.tail(n);
}

}  // namespace rmpwbc::model
