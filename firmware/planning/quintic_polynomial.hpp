// Minimum-jerk (quintic) polynomial between two states (position, velocity, acceleration) over a duration.
// The quintic is the unique minimiser of the integral of squared jerk with both ends' states fixed.
#pragma once

#include <algorithm>
#include <array>

namespace rmpwbc::planning {

struct ScalarMotion {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

class QuinticPolynomial {
 public:
  QuinticPolynomial() = default;

  // x(0) = start, x(T) = end (value, first and second derivative); duration must be > 0.
  QuinticPolynomial(const ScalarMotion& start, const ScalarMotion& end, double duration) : duration_(duration) {
    const double t = duration;
    const double t2 = t * t;
    const double t3 = t2 * t;
    const double h = end.position - start.position - start.velocity * t - 0.5 * start.acceleration * t2;
    const double dv = end.velocity - start.velocity - start.acceleration * t;
    const double da = end.acceleration - start.acceleration;
    c_[0] = start.position;
    c_[1] = start.velocity;
    c_[2] = 0.5 * start.acceleration;
    // The residual c3 t^3 + c4 t^4 + c5 t^5 must reach (h, dv, da) at t = T.
    c_[3] = (20.0 * h - 8.0 * dv * t + da * t2) / (2.0 * t3);
    c_[4] = (-30.0 * h + 14.0 * dv * t - 2.0 * da * t2) / (2.0 * t3 * t);
    c_[5] = (12.0 * h - 6.0 * dv * t + da * t2) / (2.0 * t3 * t2);
  }

  // Evaluates at time t in [0, T]; outside, the end states are held (zero velocity/acceleration if they were zero).
  [[nodiscard]] ScalarMotion evaluate(double t) const {
    if (t >= duration_) return atTime(duration_);
    return atTime(std::max(t, 0.0));
  }

  [[nodiscard]] double duration() const { return duration_; }
  [[nodiscard]] const std::array<double, 6>& coefficients() const { return c_; }

 private:
  [[nodiscard]] ScalarMotion atTime(double t) const {
    const auto& c = c_;
    ScalarMotion m;
    m.position = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    m.velocity = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
    m.acceleration = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
    return m;
  }

  std::array<double, 6> c_{};
  double duration_ = 0.0;
};

}  // namespace rmpwbc::planning
