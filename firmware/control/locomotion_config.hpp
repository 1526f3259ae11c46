// Every setting of the biped locomotion controller in one value, with units and defaults. The tuned values for
// Pat live in sim_host/config/pat.cfg (read by locomotion_config_file.hpp at start-up); these defaults are the
// data sheet's starting values where it has them.
#pragma once

#include <array>
#include <cstdint>
#include <utility>

#include "firmware/control/velocity_command.hpp"
#include "firmware/control/walk_command.hpp"
#include "firmware/estimation/state_estimator.hpp"
#include "firmware/gait/gait_types.hpp"
#include "firmware/mpc/convex_mpc.hpp"
#include "firmware/planning/swing_trajectory.hpp"
#include "firmware/planning/tvr_planner.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/wbc/wbc_config.hpp"

namespace rmpwbc::control {

inline constexpr int kMaxConfiguredCollisionPairs = 8;

enum class SwingJointTargets : std::uint8_t { kKinematics, kAcceleration };

struct LocomotionConfig {
  gait::GaitParameters gait{};
  planning::TvrParameters tvr{};
  planning::SwingParameters swing{};
  mpc::MpcParameters mpc{};
  mpc::SrbParameters srb{};
  int mpc_period_ticks = 5;            // control ticks between MPC solves (5 x 2 ms = 10 ms)
  // Control ticks between the state an MPC solve starts from and the tick its forces are applied (0: the same
  // tick). The robot solves on its own thread, so it needs at least one; the simulator applies the same delay.
  int mpc_latency_ticks = 0;
  bool mpc_reference_at_com = false;   // MPC x/y reference (lever-arm linearisation point): current CoM, else fixed
  bool tvr_model_com_velocity = false; // TVR CoM velocity: the model's (from the estimate), else the planner's
  bool tvr_heading_from_yaw = false;   // TVR heading frame: the estimated yaw, else the world frame
  // Disturbance replanning. The footstep is planned once per swing, at gait.footstep_plan_fraction (the paper: at
  // mid-swing). A push that begins just before that instant, or after it, is not in the plan: the swing lands
  // where the undisturbed pendulum would have needed it and the disturbance falls to the next step. With a
  // positive threshold, every later tick of the swing compares the planner's CoM velocity with the velocity the
  // plan's pendulum (rolled about the stance foot from the plan's state) predicts for that tick, and plans again
  // when they differ by more than the threshold, until tvr_replan_min_time before touchdown.
  double tvr_replan_velocity_error = 0.0;  // m/s; 0: plan once per swing
  double tvr_replan_min_time = 0.05;       // s; no replanning closer than this to touchdown
  // Walking: the operator's body-frame velocity command (vx forward, vy left, yaw rate) is limited, rate-limited
  // and timed out (velocity_command.hpp), then integrated into the reference the planner and the MPC track, which
  // is held near the measured robot (walk_command.hpp).
  VelocityCommandLimits walk{};
  WalkReferenceLimits walk_reference{};
  wbc::WbcConfig wbc{};
  estimation::EstimatorSettings estimator{};
  safety::SafetyLimits safety{};
  double safety_velocity_margin = 1.5;  // joint-speed fault at this multiple of the URDF velocity limit

  double body_height = 0.45;           // m, commanded base height (data sheet standing height)
  // Horizontal body-position task: the LIP feed-forward g/h (CoM - support) as the base's reference acceleration,
  // and (kinematics level) a position target that puts the CoM over the support point.
  bool body_lip_feedforward = true;
  bool body_xy_servo_to_support = true;
  // The weight shift before the first step (gait.weight_shift_duration > 0). Starting a swing with the CoM at rest
  // midway between the feet lets it fall away from the stance foot for a whole swing; instead the CoM first
  // follows a minimum-jerk path to weight_shift_com_offset from the first stance foot (toward the other foot),
  // commanded as the base's horizontal reference acceleration with this PD on the CoM.
  double weight_shift_com_offset = 0.03;  // m
  double weight_shift_kp = 100.0;         // 1/s^2
  double weight_shift_kd = 20.0;          // 1/s
  // Joint-level gains sent to the motors with the kinematics-level WBC's q_des, qd_des (data sheet: 5 / 1.5).
  double stance_joint_kp = 5.0;        // N m/rad
  double stance_joint_kd = 1.5;        // N m s/rad
  double swing_joint_kp = 5.0;
  double swing_joint_kd = 1.5;

  // Where the swing leg's joint targets q_des, qd_des come from.
  //  kKinematics: the kinematics-level WBC (with wbc.kinematic_swing_foot_task, the swing foot's reference path).
  //    Accurate foot placement (the paper's hardware set-up), but the joint PD then pulls the foot along the
  //    reference path and knows nothing of the other leg: it overrides the collision RMPs.
  //  kAcceleration: a joint reference integrated, from the state at lift-off, from the WBC's resolved
  //    acceleration (hierarchy, attractor and collision RMPs): qd_r += h qdd, q_r += h qd_r (h = estimator.dt),
  //    q_r kept within wbc.max_joint_position_step of the measured position. The joint servo then tracks the
  //    motion the RMPs decide instead of the reference path: what collision avoidance needs.
  SwingJointTargets swing_joint_targets = SwingJointTargets::kKinematics;

  // Self-collision avoidance: capsule index pairs (Robot::kDescription.capsules) handed to the collision RMPs.
  bool collision_avoidance = true;
  int num_collision_pairs = 1;
  std::array<std::pair<int, int>, kMaxConfiguredCollisionPairs> collision_pairs{{{1, 3}}};  // Pat: shank vs shank
};

}  // namespace rmpwbc::control
