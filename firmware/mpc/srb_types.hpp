// Plain data of the single-rigid-body (SRB) model used by the convex MPC.
#pragma once

#include <Eigen/Core>
#include <array>

#include "firmware/gait/gait_types.hpp"

namespace rmpwbc::mpc {

inline constexpr int kNumFeet = gait::kNumFeet;
// State order: roll-pitch-yaw (3), CoM position (3), angular velocity in the world frame (3), CoM velocity (3).
inline constexpr int kStateSize = 12;
using StateVector = Eigen::Matrix<double, kStateSize, 1>;

struct SrbParameters {
  double mass = 5.4;  // kg, whole robot (paper)
  // kg m^2, about the CoM in the body frame, whole robot at the standing posture. Estimate: the data sheet's body
  // inertia plus the legs (2 x 1.45 kg about 0.1 m beside and 0.15 m below the CoM). Replace by the generated
  // model's composite inertia when it is available.
  Eigen::Matrix3d inertia = Eigen::Vector3d(0.127, 0.099, 0.038).asDiagonal();
  double gravity = 9.81;  // m/s^2
};

struct SrbState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m, CoM in the world
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();               // rad, roll-pitch-yaw (Z-Y-X) of the body
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, world frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // m/s, CoM, world frame
};

// What the body should do over the horizon: constant-velocity reference at the commanded height, flat orientation
// at the commanded yaw.
struct MpcCommand {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, world (x, y) of the reference at the current tick
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s, world, now; turns with yaw_rate over the horizon
  double height = 0.40;                                // m, CoM height above the ground (z = 0)
  double yaw = 0.0;                                    // rad
  double yaw_rate = 0.0;                               // rad/s
};

inline constexpr int kMaxPlannedFootholds = 4;

// Where each foot pushes: now, and after each of its upcoming touchdowns (from the footstep planner).
// The contact schedule's touchdowns_ahead selects: 0 -> current[f], k > 0 -> planned[f][k - 1] (or the last
// planned one when fewer are known; the current one when none are).
struct MpcFootholds {
  std::array<Eigen::Vector3d, kNumFeet> current{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<std::array<Eigen::Vector3d, kMaxPlannedFootholds>, kNumFeet> planned{};
  std::array<int, kNumFeet> num_planned{0, 0};

  [[nodiscard]] const Eigen::Vector3d& at(int foot, int touchdowns_ahead) const {
    const auto f = static_cast<std::size_t>(foot);
    if (touchdowns_ahead <= 0 || num_planned[f] <= 0) return current[f];
    const int k = touchdowns_ahead <= num_planned[f] ? touchdowns_ahead - 1 : num_planned[f] - 1;
    return planned[f][static_cast<std::size_t>(k)];
  }
};

}  // namespace rmpwbc::mpc
