// HOLD: while the robot is held (hanging or on a stand, as in the paper's hardware test), the joints move from
// wherever they are to the stepping posture along a quintic smoothstep (zero velocity and acceleration at both
// ends), so no joint is ever commanded a step. Pure and allocation-free.
#pragma once

#include <algorithm>
#include <array>

namespace rmpwbc::app {

template <int kJoints>
class HoldRamp {
 public:
  using Joints = std::array<double, kJoints>;

  void start(const Joints& from, const Joints& to, double duration) {
    from_ = from;
    to_ = to;
    duration_ = duration > 0.0 ? duration : 0.0;
  }

  // Joint targets `t` seconds after start().
  void sample(double t, Joints& q_des, Joints& qd_des) const {
    const double u = duration_ > 0.0 ? std::clamp(t / duration_, 0.0, 1.0) : 1.0;
    const double s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    const double ds = duration_ > 0.0 && u < 1.0 ? 30.0 * u * u * (1.0 - u) * (1.0 - u) / duration_ : 0.0;
    for (int j = 0; j < kJoints; ++j) {
      q_des[j] = from_[j] + s * (to_[j] - from_[j]);
      qd_des[j] = ds * (to_[j] - from_[j]);
    }
  }

  [[nodiscard]] bool done(double t) const { return t >= duration_; }
  [[nodiscard]] const Joints& target() const { return to_; }

 private:
  Joints from_{};
  Joints to_{};
  double duration_ = 0.0;
};

}  // namespace rmpwbc::app
