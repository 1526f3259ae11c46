#include "firmware/control/velocity_command.hpp"

#include <cmath>

namespace rmpwbc::control {
namespace {

bool inRange(double v, double max) { return std::isfinite(v) && v >= 0.0 && v <= max; }

// Zero inside the band; outside it the band is subtracted, so the result is continuous in the request.
double deadband(double v, double band) {
  if (std::fabs(v) <= band) return 0.0;
  return v > 0.0 ? v - band : v + band;
}

// Clamps to [-below, above]; sets `clamped` when it had to.
double clamp(double v, double below, double above, bool& clamped) {
  if (v > above) {
    clamped = true;
    return above;
  }
  if (v < -below) {
    clamped = true;
    return -below;
  }
  return v;
}

}  // namespace

const char* VelocityCommandLimits::validate() const {
  if (!inRange(max_vx_forward, 10.0) || !inRange(max_vx_backward, 10.0) || !inRange(max_vy, 10.0)) {
    return "velocity command limits: max_vx_forward, max_vx_backward and max_vy must be finite, in [0, 10] m/s";
  }
  if (!inRange(max_yaw_rate, 10.0)) return "velocity command limits: max_yaw_rate must be finite, in [0, 10] rad/s";
  if (!inRange(deadband_linear, 10.0)) return "velocity command limits: deadband_linear must be finite, in [0, 10] m/s";
  if (!inRange(deadband_yaw, 10.0)) return "velocity command limits: deadband_yaw must be finite, in [0, 10] rad/s";
  if (!inRange(max_linear_accel, 100.0) || max_linear_accel == 0.0) {
    return "velocity command limits: max_linear_accel must be finite, in (0, 100] m/s^2 (with 0 a stale command "
           "could never return to zero)";
  }
  if (!inRange(max_yaw_accel, 100.0) || max_yaw_accel == 0.0) {
    return "velocity command limits: max_yaw_accel must be finite, in (0, 100] rad/s^2 (with 0 a stale command "
           "could never return to zero)";
  }
  return nullptr;
}

ShapedVelocityCommand velocityCommandTarget(const VelocityCommandLimits& limits, const VelocityCommandInput& input,
                                            double now, VelocityCommandStatus& status) {
  ShapedVelocityCommand t;
  status.clamped_axes = 0;
  status.deadband_axes = 0;
  // +infinity is "valid until replaced"; NaN and -infinity are not a time.
  status.rejected = !std::isfinite(input.vx) || !std::isfinite(input.vy) || !std::isfinite(input.yaw_rate) ||
                    std::isnan(input.valid_until) || (std::isinf(input.valid_until) && input.valid_until < 0.0);
  // A NaN clock cannot say the request is fresh.
  status.stale = status.rejected || !(now <= input.valid_until);
  if (status.stale) return t;  // targets zero

  const double vx = deadband(input.vx, limits.deadband_linear);
  const double vy = deadband(input.vy, limits.deadband_linear);
  const double wz = deadband(input.yaw_rate, limits.deadband_yaw);
  if (vx == 0.0 && input.vx != 0.0) status.deadband_axes |= kAxisVx;
  if (vy == 0.0 && input.vy != 0.0) status.deadband_axes |= kAxisVy;
  if (wz == 0.0 && input.yaw_rate != 0.0) status.deadband_axes |= kAxisYaw;
  bool cx = false, cy = false, cw = false;
  t.target_vx = clamp(vx, limits.max_vx_backward, limits.max_vx_forward, cx);
  t.target_vy = clamp(vy, limits.max_vy, limits.max_vy, cy);
  t.target_yaw_rate = clamp(wz, limits.max_yaw_rate, limits.max_yaw_rate, cw);
  status.clamped_axes = static_cast<std::uint8_t>((cx ? kAxisVx : 0) | (cy ? kAxisVy : 0) | (cw ? kAxisYaw : 0));
  return t;
}

const char* VelocityCommandShaper::setLimits(const VelocityCommandLimits& limits) {
  if (const char* e = limits.validate()) return e;
  limits_ = limits;
  return nullptr;
}

void VelocityCommandShaper::reset() {
  out_ = Shaped{};
  status_ = VelocityCommandStatus{};
}

const VelocityCommandShaper::Shaped& VelocityCommandShaper::update(const VelocityCommandInput& latest, double now,
                                                                   double dt) {
  const ShapedVelocityCommand t = velocityCommandTarget(limits_, latest, now, status_);
  if (status_.rejected) ++status_.rejected_inputs;
  if (status_.stale) ++status_.stale_ticks;
  out_.target_vx = t.target_vx;
  out_.target_vy = t.target_vy;
  out_.target_yaw_rate = t.target_yaw_rate;

  if (!std::isfinite(dt) || dt <= 0.0) {
    // No time passed that could be trusted: hold the output (never a jump).
    ++status_.rejected_time_steps;
  } else {
    // Linear: the (vx, vy) vector moves straight toward the target by at most max_linear_accel * dt; the last
    // step lands on the target exactly.
    const double dx = t.target_vx - out_.vx;
    const double dy = t.target_vy - out_.vy;
    const double step = limits_.max_linear_accel * dt;
    const double distance = std::hypot(dx, dy);
    if (distance <= step) {
      out_.vx = t.target_vx;
      out_.vy = t.target_vy;
    } else {
      const double s = step / distance;
      out_.vx += dx * s;
      out_.vy += dy * s;
    }
    const double dw = t.target_yaw_rate - out_.yaw_rate;
    const double yaw_step = limits_.max_yaw_accel * dt;
    if (std::fabs(dw) <= yaw_step) {
      out_.yaw_rate = t.target_yaw_rate;
    } else {
      out_.yaw_rate += dw > 0.0 ? yaw_step : -yaw_step;
    }
  }
  status_.ramping = out_.vx != out_.target_vx || out_.vy != out_.target_vy || out_.yaw_rate != out_.target_yaw_rate;
  return out_;
}

}  // namespace rmpwbc::control
