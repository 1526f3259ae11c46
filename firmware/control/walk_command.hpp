// How far the walking reference may run from the measured robot. The reference the planner and the MPC track
// starts from the measured state and integrates the shaped velocity command (velocity_command.hpp); while walking
// it is held within these distances of the robot, so that a robot that falls behind is not asked to catch up with
// a reference that ran away, and one that runs ahead is slowed by the planner's position feedback.
#pragma once

#include <cmath>

namespace rmpwbc::control {

struct WalkReferenceLimits {
  double max_lead = 0.1;      // m, ahead of the measured CoM along the command's direction, and across it
  double max_lag = 0.1;       // m, behind it along the command's direction
  double max_yaw_lead = 0.25; // rad, heading either way of the measured yaw

  [[nodiscard]] const char* validate() const {
    for (double v : {max_lead, max_lag, max_yaw_lead}) {
      if (!std::isfinite(v) || v < 0.0) return "walk reference limits must be finite and >= 0";
    }
    return nullptr;
  }
};

}  // namespace rmpwbc::control
