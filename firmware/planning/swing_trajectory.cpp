#include "firmware/planning/swing_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::planning {
namespace {

ScalarMotion rest(double x) { return ScalarMotion{x, 0.0, 0.0}; }

}  // namespace

SwingStatus SwingTrajectory::start(const Eigen::Vector3d& liftoff, const Eigen::Vector3d& target, double start_time,
                                   double duration) {
  if (!liftoff.allFinite() || !target.allFinite() || !std::isfinite(start_time) || !std::isfinite(duration) ||
      !(duration > 0.0)) {
    return SwingStatus::kInvalidInput;
  }
  started_ = true;
  start_time_ = start_time;
  duration_ = duration;
  target_ = target;
  replans_ = 0;
  xy_start_time_ = start_time;
  x_ = QuinticPolynomial(rest(liftoff.x()), rest(target.x()), duration);
  y_ = QuinticPolynomial(rest(liftoff.y()), rest(target.y()), duration);
  apex_z_ = std::max(liftoff.z(), target.z()) + parameters_.apex_height;
  const double half = 0.5 * duration;
  z_rise_ = QuinticPolynomial(rest(liftoff.z()), rest(apex_z_), half);
  z_descent_start_ = start_time + half;
  z_descent_ = QuinticPolynomial(rest(apex_z_), rest(target.z()), half);
  return SwingStatus::kOk;
}

SwingStatus SwingTrajectory::retarget(const Eigen::Vector3d& target, double time) {
  if (!started_) return SwingStatus::kNotStarted;
  if (!target.allFinite() || !std::isfinite(time)) return SwingStatus::kInvalidInput;
  const double end = touchdownTime();
  const double remaining = end - time;
  if (remaining < parameters_.min_replan_time || remaining <= 0.0) return SwingStatus::kTooLateToReplan;
  const double now = std::max(time, start_time_);
  const double left = end - now;
  // Horizontal: from the current state to rest at the new target over the remaining time.
  x_ = QuinticPolynomial(x_.evaluate(now - xy_start_time_), rest(target.x()), left);
  y_ = QuinticPolynomial(y_.evaluate(now - xy_start_time_), rest(target.y()), left);
  xy_start_time_ = now;
  // Vertical: before the apex only the descent changes (it starts at rest at the apex); after it the descent is
  // re-planned from the current state.
  if (now < z_descent_start_) {
    z_descent_ = QuinticPolynomial(rest(apex_z_), rest(target.z()), end - z_descent_start_);
  } else {
    const ScalarMotion current = z_descent_.evaluate(now - z_descent_start_);
    z_descent_ = QuinticPolynomial(current, rest(target.z()), left);
    z_descent_start_ = now;
  }
  target_ = target;
  ++replans_;
  return SwingStatus::kOk;
}

SwingSample SwingTrajectory::evaluate(double time) const {
  SwingSample s;
  if (!started_) return s;
  const ScalarMotion mx = x_.evaluate(time - xy_start_time_);
  const ScalarMotion my = y_.evaluate(time - xy_start_time_);
  const ScalarMotion mz =
      time < z_descent_start_ ? z_rise_.evaluate(time - start_time_) : z_descent_.evaluate(time - z_descent_start_);
  s.position = Eigen::Vector3d(mx.position, my.position, mz.position);
  s.velocity = Eigen::Vector3d(mx.velocity, my.velocity, mz.velocity);
  s.acceleration = Eigen::Vector3d(mx.acceleration, my.acceleration, mz.acceleration);
  s.progress = std::clamp((time - start_time_) / duration_, 0.0, 1.0);
  return s;
}

}  // namespace rmpwbc::planning
