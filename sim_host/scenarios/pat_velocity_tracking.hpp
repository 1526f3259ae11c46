// How well a walking run followed its velocity command, measured as the footstep planner sees the robot: per gait
// cycle (from a touchdown to the next touchdown of the same foot, two steps: the sideways sway cancels over it),
// the true CoM displacement over the time, in the heading frame of the cycle's mean yaw, and the yaw change over
// the time; against the operator's command (the profile's setpoint) in force over the whole cycle. A cycle that
// starts less than `settle_time` after its command began (or after walking began) is reported but not counted in
// the error: the command is ramped and the pendulum needs a few steps.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim_host/scenarios/walk_profile.hpp"

namespace rmpwbc::sim {

struct TouchdownPose {
  double time = 0.0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  // m, true CoM (world)
  double yaw = 0.0;                               // rad, true
};

struct VelocityCycle {
  double start = 0.0, end = 0.0;                       // s
  Eigen::Vector3d commanded = Eigen::Vector3d::Zero();  // vx, vy (m/s, heading frame), yaw rate (rad/s)
  Eigen::Vector3d achieved = Eigen::Vector3d::Zero();
  bool counted = false;   // settled: counted in the errors
};

struct VelocityTracking {
  std::vector<VelocityCycle> cycles;
  int counted = 0;
  double linear_rms = 0.0;    // m/s, RMS over counted cycles of |achieved - commanded| (vx, vy)
  double yaw_rate_rms = 0.0;  // rad/s
  double max_linear_error = 0.0;
  double max_yaw_rate_error = 0.0;
  // The linear error split along the heading frame's axes (counted cycles): which way the robot misses. RMS and
  // mean (achieved - commanded), m/s.
  double forward_rms = 0.0, forward_mean = 0.0;
  double lateral_rms = 0.0, lateral_mean = 0.0;
};

// `touchdowns` in time order (alternating feet); `walk_start` is when walking could begin (the first lift-off).
VelocityTracking measureVelocityTracking(const std::vector<TouchdownPose>& touchdowns, const WalkProfile& profile,
                                         double walk_start, double settle_time = 2.0);

}  // namespace rmpwbc::sim
