// A scripted velocity course for pat-sim walk: from each setpoint's time on, the operator commands its body-frame
// velocity (vx forward, vy left, yaw rate). Read from a CSV file with the header `time_s,vx_mps,vy_mps,yaw_rate_radps`
// (times strictly increasing, from 0; every value finite; at most 10,000 rows); '#' starts a comment line.
#pragma once

#include <string>
#include <vector>

namespace rmpwbc::sim {

struct WalkSetpoint {
  double time = 0.0;      // s, run time from which this command holds
  double vx = 0.0;        // m/s
  double vy = 0.0;        // m/s
  double yaw_rate = 0.0;  // rad/s
};
using WalkProfile = std::vector<WalkSetpoint>;

// Throws std::runtime_error naming the file and line.
WalkProfile readWalkProfile(const std::string& path);
// The setpoint in force at time t (the first one before it starts).
const WalkSetpoint& walkSetpointAt(const WalkProfile& profile, double t);

}  // namespace rmpwbc::sim
