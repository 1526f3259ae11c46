#include "sim_host/scenarios/pat_velocity_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rmpwbc::sim {

VelocityTracking measureVelocityTracking(const std::vector<TouchdownPose>& touchdowns, const WalkProfile& profile,
                                         double walk_start, double settle_time) {
  VelocityTracking out;
  if (profile.empty()) return out;
  double linear_sum = 0.0;
  double yaw_sum = 0.0;
  for (std::size_t k = 2; k < touchdowns.size(); ++k) {
    const TouchdownPose& a = touchdowns[k - 2];
    const TouchdownPose& b = touchdowns[k];
    const double dt = b.time - a.time;
    if (!(dt > 0.0)) continue;
    VelocityCycle c;
    c.start = a.time;
    c.end = b.time;
    const double turn = std::remainder(b.yaw - a.yaw, 2.0 * std::numbers::pi);
    const double heading = a.yaw + 0.5 * turn;
    const Eigen::Vector2d d = b.com - a.com;
    const double ch = std::cos(heading), sh = std::sin(heading);
    c.achieved = Eigen::Vector3d((ch * d.x() + sh * d.y()) / dt, (-sh * d.x() + ch * d.y()) / dt, turn / dt);
    // The command must be the same over the whole cycle; a cycle across a change is not compared.
    const WalkSetpoint& s = walkSetpointAt(profile, a.time);
    const WalkSetpoint& e = walkSetpointAt(profile, b.time);
    c.commanded = Eigen::Vector3d(s.vx, s.vy, s.yaw_rate);
    const double began = std::max(s.time, walk_start);
    c.counted = &s == &e && a.time >= began + settle_time;
    if (c.counted) {
      const double linear = (c.achieved.head<2>() - c.commanded.head<2>()).norm();
      const double yaw = std::abs(c.achieved.z() - c.commanded.z());
      linear_sum += linear * linear;
      const Eigen::Vector2d miss = c.achieved.head<2>() - c.commanded.head<2>();
      out.forward_rms += miss.x() * miss.x();
      out.lateral_rms += miss.y() * miss.y();
      out.forward_mean += miss.x();
      out.lateral_mean += miss.y();
      yaw_sum += yaw * yaw;
      out.max_linear_error = std::max(out.max_linear_error, linear);
      out.max_yaw_rate_error = std::max(out.max_yaw_rate_error, yaw);
      ++out.counted;
    }
    out.cycles.push_back(c);
  }
  if (out.counted > 0) {
    out.linear_rms = std::sqrt(linear_sum / out.counted);
    out.yaw_rate_rms = std::sqrt(yaw_sum / out.counted);
    out.forward_rms = std::sqrt(out.forward_rms / out.counted);
    out.lateral_rms = std::sqrt(out.lateral_rms / out.counted);
    out.forward_mean /= out.counted;
    out.lateral_mean /= out.counted;
  }
  return out;
}

}  // namespace rmpwbc::sim
