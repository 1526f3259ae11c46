// Every gain and parameter of the whole-body controller in one place, with units and defaults.
//
// Defaults are the data sheet's starting values (the lab's public code) where it has them, and our choices for
// Pat otherwise (marked "ours"). They are starting points for tuning in the simulator, not a verified set.
#pragma once

#include <Eigen/Core>
#include <array>

#include "firmware/rmp/collision_rmp.hpp"
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"
#include "firmware/wbc/task.hpp"
#include "firmware/wbc/wbic.hpp"

namespace rmpwbc::wbc {

// The built-in task kinds the configured hierarchy can name (after the contacts, which always come first).
enum class HierarchyTask { kBodyOrientation, kBodyPosition };
inline constexpr int kMaxHierarchyLevels = 4;

struct WbcConfig {
  // --- Task hierarchy (acceleration level and kinematics level) ---------------------------------------------
  // Priority order after the contacts. Paper: contact, body orientation, body position, then the RMPs.
  std::array<HierarchyTask, kMaxHierarchyLevels> hierarchy{HierarchyTask::kBodyOrientation,
                                                           HierarchyTask::kBodyPosition};
  int hierarchy_size = 2;
  // Body orientation: log-map error in the world frame. Kp 1/s^2, Kd 1/s (data sheet: 50 / 1).
  TaskGains body_orientation{Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(1.0)};
  // Body (base origin) position, world frame. Kp 1/s^2, Kd 1/s (data sheet: 50 / 1).
  TaskGains body_position{Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(1.0)};

  // --- RMPs ----------------------------------------------------------------------------------------------------
  // Swing-foot attractor RMP: the foot-position PD policy. Kp 1/s^2, Kd 1/s (data sheet foot task: 300 / 15).
  TaskGains swing_foot{Eigen::Vector3d::Constant(300.0), Eigen::Vector3d::Constant(15.0)};
  double swing_attractor_metric_scale = 1.0;  // dimensionless multiplier on Lambda (ours)
  // Lambda = (J A^-1 J^T)^+ from the floating-base inverse inertia (default, the paper's: the base may move) or
  // from the joint block only, as if the base were welded (A^-1 replaced by blockdiag(0, A_jj^-1)). For a robot
  // whose base really is held (Mini Cheetah's fixed-base experiment) the second is the feet's true effective
  // mass; it weighs the attractors against the collision RMPs differently (an ablation, docs/experiments/self-collision.md).
  bool attractor_metric_fixed_base = false;
  rmp::CollisionRmpParams collision{};        // see rmp/collision_rmp.hpp (ours; the paper gives none)

  // --- WBIC ----------------------------------------------------------------------------------------------------
  // Q1 (reaction-force relaxation) 1.0 and Q2 (floating-base relaxation) 0.1 as in the data sheet; the lab used
  // 1000 for Q2 in locomotion states (trusting the MPC forces less than the base acceleration).
  WbicWeights wbic{1.0, 0.1};
  double friction_coefficient = 0.7;  // mu of the friction pyramid (data sheet 0.7)
  // Normal-force bounds, N, used when the command does not ramp them. Data sheet 2 .. 1500 N is the lab's generic
  // value; Pat weighs 53 N, so we cap at 150 N (about three body weights, enough for touchdown) (ours).
  double normal_force_min = 2.0;
  double normal_force_max = 150.0;

  // --- Kinematics-level WBC (joint position / velocity commands) ---------------------------------------------
  // Adds each swing foot's position task after the body tasks (Kim et al.; the paper uses it on hardware for
  // foot placement). Turn off when the collision RMPs must be free to deflect the foot (ours: on).
  bool kinematic_swing_foot_task = true;
  double max_joint_position_step = 0.2;  // rad, |q_des - q| per joint is clipped to this (ours)

  // --- Numerics ------------------------------------------------------------------------------------------------
  // Truncated eigen pseudo-inverses (rmp/symmetric_pseudo_inverse.hpp): relative and absolute eigenvalue cuts.
  rmp::PseudoInverseSettings task_pinv{1e-9, 1e-12};       // (J_pre A^-1 J_pre^T)^+ of each level
  rmp::PseudoInverseSettings rmp_pinv{1e-9, 1e-12};        // M_rmp^+ and the attractor's Lambda
  rmp::PseudoInverseSettings kinematic_pinv{1e-9, 1e-12};  // (J_pre J_pre^T)^+ of the kinematics level
};

}  // namespace rmpwbc::wbc
