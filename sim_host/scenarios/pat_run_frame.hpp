// One control tick of a Pat simulation as the run log and the figures see it: plain numbers (no controller or
// model types), filled by the scenario's per-tick callback from the simulator's truth, the sensors and commands
// of the tick and the controller's status. Kept per tick for the figures (pat_run_figures.hpp) and encoded into
// the MCAP log (pat_run_log.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planning/stepping_region.hpp"

namespace rmpwbc::sim {

inline constexpr int kRunJoints = 6;
inline constexpr int kRunBodies = 7;    // floating base + 6 links
inline constexpr int kRunCapsules = 4;  // thighs and shanks (Pat::kDescription.capsules)

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // x, y, z, w

struct RunCapsule {
  Vec3 p0{}, p1{};  // world
  double radius = 0.0;
};

struct PatRunFrame {
  std::uint64_t tick = 0;
  std::int64_t time_ns = 0;
  // Truth (simulator).
  std::array<double, 13> q{};                    // base position, quaternion x y z w, joints (rad)
  std::array<double, 12> v{};                    // base linear, angular (base frame), joint rates
  std::array<Vec3, kRunBodies> body_position{};  // world
  std::array<Quat, kRunBodies> body_rotation{};  // body to world
  std::array<Vec3, 2> foot_position{};           // world (foot centres)
  std::array<Vec3, 2> foot_force{};              // N, ground reaction on each foot
  std::array<RunCapsule, kRunCapsules> capsules{};
  bool in_collision = false;                     // two capsules overlap (the simulator's detector)
  Vec3 push_force{};                             // N, on the base this tick (zero when no push acts)
  // What the controller read and sent.
  std::array<double, kRunJoints> joint_position{}, joint_velocity{}, joint_torque{};
  std::array<double, kRunJoints> q_des{}, qd_des{}, kp{}, kd{}, tau_ff{};
  std::array<double, kRunJoints> tau_applied{};  // N m, the simulator's last physics step
  Quat imu_orientation{0, 0, 0, 1};
  Vec3 imu_angular_velocity{}, imu_acceleration{};
  bool imu_valid = false;
  Vec3 mocap_position{}, mocap_velocity{};
  bool mocap_valid = false;
  // The controller.
  Vec3 estimate_position{}, estimate_velocity{};  // world
  double heading = 0.0;                           // rad, the stepping region's heading frame
  planning::SteppingRegionParameters region{};    // the stepping region the controller uses (constant in a run)
  const char* phase = "";
  std::array<bool, 2> in_contact{}, touchdown{};
  const char* mpc_status = "";
  std::array<Vec3, 2> mpc_force{}, wbc_force{};
  std::array<Vec3, 2> footstep_target{};
  bool footstep_planned = false, footstep_clamped = false;
  double min_capsule_distance = 0.0;
  int active_collision_rmps = 0;
  int qp_iterations = 0;
  const char* safety_state = "";
  const char* safety_reason = "";
  std::uint64_t mpc_sequence = 0, mpc_late_results = 0;
  // Timing of the tick (ns, wall clock of the simulator's process).
  std::int64_t read_ns = 0, control_ns = 0, write_ns = 0, total_ns = 0;
};

}  // namespace rmpwbc::sim
