// The velocity command the locomotion controller walks with: the operator's body-frame command (vx forward, vy
// left, yaw rate), valid until a time, shaped on the control tick into the command the reference integrates:
// clamped per axis, zero inside a deadband (continuous outside it), zero when stale or not finite, and changed by
// at most max_accel * dt per tick, so a step of the stick is never a step of the reference. A pure value: no
// allocation, no system call; the simulator and the firmware shape alike.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpwbc::control {

struct WalkCommandLimits {
  double max_forward = 0.3;       // m/s
  double max_backward = 0.2;      // m/s (magnitude)
  double max_lateral = 0.15;      // m/s (magnitude, either side)
  double max_yaw_rate = 0.5;      // rad/s (magnitude)
  double deadband_linear = 0.02;  // m/s: smaller commands are zero; larger ones are stretched to reach the limit
  double deadband_yaw = 0.05;     // rad/s
  double max_linear_accel = 0.5;  // m/s^2, per axis
  double max_yaw_accel = 1.0;     // rad/s^2
  // The reference the planner and the MPC track starts from the measured state and integrates the command; when
  // the robot falls behind, the reference is held this close to it (position, heading).
  double max_reference_lead = 0.1;  // m, ahead of the robot along the command, and across it
  double max_reference_lag = 0.25;  // m, behind the robot along the command
  double max_reference_yaw_lead = 0.25;  // rad
};

// Null when the limits are usable, else the problem.
inline const char* validate(const WalkCommandLimits& l) {
  const double values[] = {l.max_forward,     l.max_backward,  l.max_lateral,        l.max_yaw_rate,
                           l.deadband_linear, l.deadband_yaw,  l.max_linear_accel,   l.max_yaw_accel,
                           l.max_reference_lead, l.max_reference_lag, l.max_reference_yaw_lead};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0) return "walk limits must be finite and >= 0";
  }
  if (!(l.max_linear_accel > 0.0) || !(l.max_yaw_accel > 0.0)) return "walk accelerations must be > 0";
  return nullptr;
}

struct WalkCommand {
  double vx = 0.0;        // m/s, body (heading) frame, forward
  double vy = 0.0;        // m/s, left
  double yaw_rate = 0.0;  // rad/s
  double valid_until = std::numeric_limits<double>::infinity();  // s, controller clock
};

struct WalkCommandStatus {
  bool stale = false;           // the last input's validity has ended (or it was not finite): target zero
  bool clamped = false;         // the input exceeded a limit
  bool ramping = false;         // the output has not reached the target yet
  long long rejected_inputs = 0;  // inputs with a non-finite value
};

class WalkCommandShaper {
 public:
  void setLimits(const WalkCommandLimits& limits) { limits_ = limits; }
  void reset() {
    input_ = WalkCommand{0.0, 0.0, 0.0, -std::numeric_limits<double>::infinity()};
    output_ = WalkCommand{};
    status_ = WalkCommandStatus{};
  }
  // A new input (replaces the last); a non-finite velocity is refused and counted (the last input goes stale).
  void setInput(const WalkCommand& input) {
    if (!std::isfinite(input.vx) || !std::isfinite(input.vy) || !std::isfinite(input.yaw_rate) ||
        std::isnan(input.valid_until)) {
      ++status_.rejected_inputs;
      input_.valid_until = -std::numeric_limits<double>::infinity();
      return;
    }
    input_ = input;
  }
  // One control tick at time `now`, `dt` after the previous one.
  const WalkCommand& update(double now, double dt) {
    status_.stale = !(now <= input_.valid_until);
    double tx = 0.0, ty = 0.0, tw = 0.0;
    status_.clamped = false;
    if (!status_.stale) {
      tx = shape(input_.vx, limits_.deadband_linear, limits_.max_forward, limits_.max_backward);
      ty = shape(input_.vy, limits_.deadband_linear, limits_.max_lateral, limits_.max_lateral);
      tw = shape(input_.yaw_rate, limits_.deadband_yaw, limits_.max_yaw_rate, limits_.max_yaw_rate);
      status_.clamped = input_.vx > limits_.max_forward || input_.vx < -limits_.max_backward ||
                        std::abs(input_.vy) > limits_.max_lateral || std::abs(input_.yaw_rate) > limits_.max_yaw_rate;
    }
    const double dv = limits_.max_linear_accel * dt;
    const double dw = limits_.max_yaw_accel * dt;
    output_.vx += std::clamp(tx - output_.vx, -dv, dv);
    output_.vy += std::clamp(ty - output_.vy, -dv, dv);
    output_.yaw_rate += std::clamp(tw - output_.yaw_rate, -dw, dw);
    status_.ramping = output_.vx != tx || output_.vy != ty || output_.yaw_rate != tw;
    return output_;
  }
  [[nodiscard]] const WalkCommand& output() const { return output_; }
  [[nodiscard]] const WalkCommand& input() const { return input_; }
  [[nodiscard]] const WalkCommandStatus& status() const { return status_; }

 private:
  // Zero inside the band; outside it the band is taken off and the rest stretched so that the limit is still
  // reached at the limit (continuous at the band's edge), then clamped.
  static double shape(double v, double band, double max_positive, double max_negative) {
    const double limit = v > 0.0 ? max_positive : max_negative;
    const double magnitude = std::abs(v);
    if (magnitude <= band || !(limit > band)) return 0.0;
    const double shaped = std::min(limit, (magnitude - band) * limit / (limit - band));
    return v > 0.0 ? shaped : -shaped;
  }
  WalkCommandLimits limits_{};
  WalkCommand input_{0.0, 0.0, 0.0, -std::numeric_limits<double>::infinity()};
  WalkCommand output_{};
  WalkCommandStatus status_{};
};

}  // namespace rmpwbc::control
