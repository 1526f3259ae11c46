#include "firmware/planning/tvr_planner.hpp"

#include <algorithm>
#include <cmath>

namespace rmpwbc::planning {
namespace {

Eigen::Matrix2d rotation(double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

bool finite(const Eigen::Vector2d& v) { return v.allFinite(); }

}  // namespace

TvrPlanner::TvrPlanner() = default;

TvrError TvrPlanner::validate(const TvrParameters& p) {
  for (double x : {p.reversal_time, p.kappa.x(), p.kappa.y(), p.max_position_error, p.nominal_step_width,
                   p.gravity}) {
    if (!std::isfinite(x)) return TvrError::kNonFinite;
  }
  if (!(p.reversal_time > 0.0)) return TvrError::kBadReversalTime;
  if (p.kappa.x() > 0.0 || p.kappa.y() > 0.0) return TvrError::kBadKappa;
  if (p.max_position_error < 0.0 || p.nominal_step_width < 0.0) return TvrError::kBadSaturation;
  if (!(p.gravity > 0.0)) return TvrError::kBadGravity;
  if (planning::validate(p.region) != RegionError::kNone) return TvrError::kBadRegion;
  return TvrError::kNone;
}

TvrError TvrPlanner::setParameters(const TvrParameters& parameters) {
  const TvrError error = validate(parameters);
  if (error == TvrError::kNone) parameters_ = parameters;
  return error;
}

Eigen::Vector2d TvrPlanner::footstepAtSwitch(const LipState& s, const Eigen::Vector2d& reference,
                                             const Eigen::Vector2d& commanded_velocity, gait::Foot swing_foot,
                                             double omega, double step_duration, double heading) const {
  const TvrParameters& p = parameters_;
  const Eigen::Matrix2d r = rotation(heading);
  // Heading-frame quantities (rotation only; the origin does not matter for differences).
  const Eigen::Vector2d v = r.transpose() * s.velocity;
  const Eigen::Vector2d v_cmd = r.transpose() * commanded_velocity;
  Eigen::Vector2d error = r.transpose() * (reference - s.position);
  error = error.cwiseMax(-p.max_position_error).cwiseMin(p.max_position_error);

  const double half = 0.5 * omega * step_duration;
  const double coth_half = 1.0 / std::tanh(half);
  const double tanh_half = std::tanh(half);
  const double coth_reversal = 1.0 / std::tanh(omega * p.reversal_time);
  const double side = swing_foot == gait::Foot::kLeft ? 1.0 : -1.0;

  // Nominal orbit: walking with step length L = v_cmd T (both axes) plus lateral sway of width W.
  //   CoM-to-new-foot offset at the switch n = L/2 (+ side W/2 laterally)
  //   CoM velocity at the switch   v* = w (L/2) coth(w T/2) (+ side w (W/2) tanh(w T/2) laterally)
  const Eigen::Vector2d half_step = 0.5 * step_duration * v_cmd;
  Eigen::Vector2d nominal_offset = half_step;
  Eigen::Vector2d nominal_velocity = omega * coth_half * half_step;
  nominal_offset.y() += side * 0.5 * p.nominal_step_width;
  nominal_velocity.y() += side * omega * 0.5 * p.nominal_step_width * tanh_half;

  const Eigen::Vector2d offset =
      nominal_offset + (coth_reversal / omega) * (v - nominal_velocity) + p.kappa.cwiseProduct(error);
  return s.position + r * offset;
}

TvrStatus TvrPlanner::plan(const TvrInput& in, TvrOutput& out, int num_steps) const {
  const TvrParameters& p = parameters_;
  num_steps = std::clamp(num_steps, 1, kMaxPlannedSteps);
  const bool valid = finite(in.com_position) && finite(in.com_velocity) && finite(in.stance_foot) &&
                     finite(in.reference_position) && finite(in.commanded_velocity) && std::isfinite(in.heading) &&
                     std::isfinite(in.com_height) && in.com_height > 0.0 && std::isfinite(in.time_to_switch) &&
                     in.time_to_switch >= 0.0 && std::isfinite(in.step_duration) && in.step_duration > 0.0;
  const Eigen::Matrix2d r = rotation(std::isfinite(in.heading) ? in.heading : 0.0);
  if (!valid) {
    // Safe reaction: put the foot beside the stance foot at the nominal width and report the bad input.
    out.status = TvrStatus::kInvalidInput;
    const double side = in.swing_foot == gait::Foot::kLeft ? 1.0 : -1.0;
    const Eigen::Vector2d stance = finite(in.stance_foot) ? in.stance_foot : Eigen::Vector2d::Zero();
    Eigen::Vector2d offset(0.0, side * p.nominal_step_width);
    clampToSteppingRegion(p.region, in.swing_foot, offset);
    out.switch_state = LipState{};
    out.unclamped_footstep = stance + r * offset;
    out.steps[0] = PlannedStep{in.swing_foot, out.unclamped_footstep, 0.0, true};
    out.num_steps = 1;
    return out.status;
  }
  const double omega = lipOmega(p.gravity, in.com_height);
  LipState state{in.com_position, in.com_velocity};
  state = propagateLip(state, in.stance_foot, omega, in.time_to_switch);
  out.switch_state = state;

  Eigen::Vector2d stance = in.stance_foot;
  gait::Foot swing = in.swing_foot;
  double touchdown = in.time_to_switch;
  for (int k = 0; k < num_steps; ++k) {
    const Eigen::Vector2d reference = in.reference_position + touchdown * in.commanded_velocity;
    const Eigen::Vector2d raw =
        footstepAtSwitch(state, reference, in.commanded_velocity, swing, omega, in.step_duration, in.heading);
    Eigen::Vector2d offset = r.transpose() * (raw - stance);
    const bool clamped = clampToSteppingRegion(p.region, swing, offset);
    const Eigen::Vector2d foot = stance + r * offset;
    if (k == 0) out.unclamped_footstep = raw;
    out.steps[static_cast<std::size_t>(k)] = PlannedStep{swing, foot, touchdown, clamped};
    // Roll the pendulum about the new foot until the next switch.
    state = propagateLip(state, foot, omega, in.step_duration);
    stance = foot;
    swing = gait::otherFoot(swing);
    touchdown += in.step_duration;
  }
  out.num_steps = num_steps;
  out.status = TvrStatus::kOk;
  return out.status;
}

}  // namespace rmpwbc::planning
