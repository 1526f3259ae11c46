#include "firmware/control/locomotion_config_file.hpp"

#include <limits>

namespace rmpwbc::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void readGains(config::ConfigFile& f, const std::string& prefix, wbc::TaskGains& g) {
  for (int axis = 0; axis < 3; ++axis) {
    const char* name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    g.kp[axis] = f.getDouble(prefix + ".kp_" + name, g.kp[axis], 0.0, 1e5);
    g.kd[axis] = f.getDouble(prefix + ".kd_" + name, g.kd[axis], 0.0, 1e4);
  }
}

}  // namespace

void readLocomotionConfig(config::ConfigFile& f, LocomotionConfig& c) {
  // [gait]
  c.gait.period = f.getDouble("gait.period", c.gait.period, 0.1, 5.0);
  c.gait.dual_support_duration = f.getDouble("gait.dual_support", c.gait.dual_support_duration, 0.0, 1.0);
  c.gait.unload_duration = f.getDouble("gait.unload", c.gait.unload_duration, 1e-3, 1.0);
  c.gait.load_duration = f.getDouble("gait.load", c.gait.load_duration, 1e-3, 1.0);
  c.gait.max_normal_force = f.getDouble("gait.max_normal_force", c.gait.max_normal_force, 1.0, 5000.0);
  c.gait.min_normal_force = f.getDouble("gait.min_normal_force", c.gait.min_normal_force, 0.0, 5000.0);
  c.gait.footstep_plan_fraction = f.getDouble("gait.plan_fraction", c.gait.footstep_plan_fraction, 0.0, 0.99);
  c.gait.first_swing_foot =
      f.getChoice("gait.first_swing", "right", {"left", "right"}) == "left" ? gait::Foot::kLeft : gait::Foot::kRight;
  c.gait.weight_shift_duration = f.getDouble("gait.weight_shift", c.gait.weight_shift_duration, 0.0, 10.0);
  c.weight_shift_com_offset = f.getDouble("gait.weight_shift_offset", c.weight_shift_com_offset, 0.0, 1.0);
  c.weight_shift_kp = f.getDouble("gait.weight_shift_kp", c.weight_shift_kp, 0.0, 1e4);
  c.weight_shift_kd = f.getDouble("gait.weight_shift_kd", c.weight_shift_kd, 0.0, 1e3);
  // [tvr]
  c.tvr.reversal_time = f.getDouble("tvr.reversal_time", c.tvr.reversal_time, 0.01, 2.0);
  c.tvr.kappa.x() = f.getDouble("tvr.kappa_x", c.tvr.kappa.x(), -5.0, 0.0);
  c.tvr.kappa.y() = f.getDouble("tvr.kappa_y", c.tvr.kappa.y(), -5.0, 0.0);
  c.tvr.max_position_error = f.getDouble("tvr.max_position_error", c.tvr.max_position_error, 0.0, 2.0);
  c.tvr.nominal_step_width = f.getDouble("tvr.nominal_step_width", c.tvr.nominal_step_width, 0.0, 1.0);
  const std::string region = f.getChoice("tvr.region", c.tvr.region.type == planning::SteppingRegionType::kExtended
                                                           ? "extended" : "conservative",
                                         {"conservative", "extended"});
  c.tvr.region.type =
      region == "extended" ? planning::SteppingRegionType::kExtended : planning::SteppingRegionType::kConservative;
  c.tvr.region.min_forward = f.getDouble("tvr.min_forward", c.tvr.region.min_forward, -2.0, 2.0);
  c.tvr.region.max_forward = f.getDouble("tvr.max_forward", c.tvr.region.max_forward, -2.0, 2.0);
  c.tvr.region.max_outward = f.getDouble("tvr.max_outward", c.tvr.region.max_outward, 0.0, 2.0);
  c.tvr.region.conservative_min_width =
      f.getDouble("tvr.conservative_min_width", c.tvr.region.conservative_min_width, 0.0, 2.0);
  c.tvr.region.max_crossing = f.getDouble("tvr.max_crossing", c.tvr.region.max_crossing, 0.0, 2.0);
  c.tvr.region.side_by_side_min_width =
      f.getDouble("tvr.side_by_side_min_width", c.tvr.region.side_by_side_min_width, 0.0, 2.0);
  c.tvr.region.crossing_clearance = f.getDouble("tvr.crossing_clearance", c.tvr.region.crossing_clearance, 0.0, 2.0);
  c.tvr.region.crossing_clearance_slope =
      f.getDouble("tvr.crossing_clearance_slope", c.tvr.region.crossing_clearance_slope, 0.0, 10.0);
  c.tvr_model_com_velocity = f.getBool("tvr.model_com_velocity", c.tvr_model_com_velocity);
  c.tvr_heading_from_yaw = f.getBool("tvr.heading_from_yaw", c.tvr_heading_from_yaw);
  c.tvr_replan_velocity_error =
      f.getDouble("tvr.replan_velocity_error", c.tvr_replan_velocity_error, 0.0, 10.0);
  c.tvr_replan_min_time = f.getDouble("tvr.replan_min_time", c.tvr_replan_min_time, 0.0, 1.0);
  // [walk]
  c.walk.max_vx_forward = f.getDouble("walk.max_vx_forward", c.walk.max_vx_forward, 0.0, 10.0);
  c.walk.max_vx_backward = f.getDouble("walk.max_vx_backward", c.walk.max_vx_backward, 0.0, 10.0);
  c.walk.max_vy = f.getDouble("walk.max_vy", c.walk.max_vy, 0.0, 10.0);
  c.walk.max_yaw_rate = f.getDouble("walk.max_yaw_rate", c.walk.max_yaw_rate, 0.0, 10.0);
  c.walk.deadband_linear = f.getDouble("walk.deadband_linear", c.walk.deadband_linear, 0.0, 1.0);
  c.walk.deadband_yaw = f.getDouble("walk.deadband_yaw", c.walk.deadband_yaw, 0.0, 1.0);
  c.walk.max_linear_accel = f.getDouble("walk.max_linear_accel", c.walk.max_linear_accel, 1e-3, 100.0);
  c.walk.max_yaw_accel = f.getDouble("walk.max_yaw_accel", c.walk.max_yaw_accel, 1e-3, 100.0);
  c.walk_reference.max_lead = f.getDouble("walk.max_reference_lead", c.walk_reference.max_lead, 0.0, 2.0);
  c.walk_reference.max_lag = f.getDouble("walk.max_reference_lag", c.walk_reference.max_lag, 0.0, 2.0);
  c.walk_reference.max_yaw_lead =
      f.getDouble("walk.max_reference_yaw_lead", c.walk_reference.max_yaw_lead, 0.0, 3.2);
  // [swing]
  c.swing.apex_height = f.getDouble("swing.apex_height", c.swing.apex_height, 0.0, 0.5);
  c.swing.min_replan_time = f.getDouble("swing.min_replan_time", c.swing.min_replan_time, 0.0, 1.0);
  // [mpc]
  c.mpc.enabled = f.getBool("mpc.enabled", c.mpc.enabled);
  c.mpc.dt = f.getDouble("mpc.dt", c.mpc.dt, 1e-3, 0.5);
  c.mpc.horizon_steps = f.getInt("mpc.horizon_steps", c.mpc.horizon_steps, 1, 20);
  c.mpc.friction = f.getDouble("mpc.friction", c.mpc.friction, 0.01, 5.0);
  static const char* kStateNames[12] = {"roll", "pitch", "yaw", "x", "y", "z", "wx", "wy", "wz", "vx", "vy", "vz"};
  for (int i = 0; i < 12; ++i) {
    c.mpc.state_weights[i] =
        f.getDouble(std::string("mpc.weight_") + kStateNames[i], c.mpc.state_weights[i], 0.0, 1e8);
  }
  c.mpc.force_weights.setConstant(f.getDouble("mpc.force_weight", c.mpc.force_weights.x(), 1e-12, 1e3));
  c.mpc_period_ticks = f.getInt("mpc.period_ticks", c.mpc_period_ticks, 1, 1000);
  c.mpc_latency_ticks = f.getInt("mpc.latency_ticks", c.mpc_latency_ticks, 0, 999);
  c.mpc_reference_at_com = f.getBool("mpc.reference_at_com", c.mpc_reference_at_com);
  c.srb.mass = f.getDouble("mpc.mass", c.srb.mass, 0.1, 1000.0);
  c.srb.inertia(0, 0) = f.getDouble("mpc.inertia_xx", c.srb.inertia(0, 0), 1e-6, 100.0);
  c.srb.inertia(1, 1) = f.getDouble("mpc.inertia_yy", c.srb.inertia(1, 1), 1e-6, 100.0);
  c.srb.inertia(2, 2) = f.getDouble("mpc.inertia_zz", c.srb.inertia(2, 2), 1e-6, 100.0);
  // [wbc]
  readGains(f, "wbc.body_orientation", c.wbc.body_orientation);
  readGains(f, "wbc.body_position", c.wbc.body_position);
  readGains(f, "wbc.swing_foot", c.wbc.swing_foot);
  c.wbc.wbic.reaction_force = f.getDouble("wbc.weight_reaction_force", c.wbc.wbic.reaction_force, 1e-9, 1e9);
  c.wbc.wbic.floating_base = f.getDouble("wbc.weight_floating_base", c.wbc.wbic.floating_base, 1e-9, 1e9);
  c.wbc.friction_coefficient = f.getDouble("wbc.friction", c.wbc.friction_coefficient, 0.01, 5.0);
  c.wbc.normal_force_min = f.getDouble("wbc.normal_force_min", c.wbc.normal_force_min, 0.0, 5000.0);
  c.wbc.normal_force_max = f.getDouble("wbc.normal_force_max", c.wbc.normal_force_max, 0.0, 5000.0);
  c.wbc.kinematic_swing_foot_task = f.getBool("wbc.kinematic_swing_foot_task", c.wbc.kinematic_swing_foot_task);
  c.wbc.max_joint_position_step = f.getDouble("wbc.max_joint_position_step", c.wbc.max_joint_position_step, 0.0, 3.0);
  c.wbc.swing_attractor_metric_scale =
      f.getDouble("wbc.swing_attractor_metric_scale", c.wbc.swing_attractor_metric_scale, 0.0, 1e6);
  // [collision] the paper's collision RMP
  rmp::CollisionRmpParams& r = c.wbc.collision;
  c.collision_avoidance = f.getBool("collision.enabled", c.collision_avoidance);
  // Pat's capsules: 0 left thigh, 1 left shank, 2 right thigh, 3 right shank.
  if (f.getChoice("collision.pairs", "shanks", {"shanks", "legs"}) == "legs") {
    c.num_collision_pairs = 4;
    c.collision_pairs[0] = {1, 3};
    c.collision_pairs[1] = {1, 2};
    c.collision_pairs[2] = {0, 3};
    c.collision_pairs[3] = {0, 2};
  }
  r.kp = f.getDouble("collision.kp", r.kp, 0.0, 1e5);
  r.lp = f.getDouble("collision.lp", r.lp, 1e-6, 10.0);
  r.kd = f.getDouble("collision.kd", r.kd, 0.0, 1e5);
  r.ld = f.getDouble("collision.ld", r.ld, 1e-6, 10.0);
  r.eps_d = f.getDouble("collision.eps_d", r.eps_d, 1e-9, 10.0);
  r.mu = f.getDouble("collision.mu", r.mu, 0.0, 1e5);
  r.lm = f.getDouble("collision.lm", r.lm, 1e-6, 10.0);
  r.eps_m = f.getDouble("collision.eps_m", r.eps_m, 1e-9, 10.0);
  r.r = f.getDouble("collision.r", r.r, 1e-6, 10.0);
  r.vd = f.getDouble("collision.vd", r.vd, 1e-6, 100.0);
  // [joints] gains sent to the motors
  c.stance_joint_kp = f.getDouble("joints.stance_kp", c.stance_joint_kp, 0.0, 500.0);
  c.stance_joint_kd = f.getDouble("joints.stance_kd", c.stance_joint_kd, 0.0, 5.0);
  c.swing_joint_kp = f.getDouble("joints.swing_kp", c.swing_joint_kp, 0.0, 500.0);
  c.swing_joint_kd = f.getDouble("joints.swing_kd", c.swing_joint_kd, 0.0, 5.0);
  c.swing_joint_targets =
      f.getChoice("joints.swing_targets",
                  c.swing_joint_targets == SwingJointTargets::kAcceleration ? "acceleration" : "kinematics",
                  {"kinematics", "acceleration"}) == "acceleration"
          ? SwingJointTargets::kAcceleration
          : SwingJointTargets::kKinematics;
  // [body]
  // Range from Pat's legs (the robots' data sheet, pat.urdf): base to hip 0.068 m + thigh 0.2085 m + shank 0.23 m = 0.507 m
  // with a straight knee, where the leg Jacobian is singular; 0.48 m keeps a knee bend. Below 0.30 m the base is
  // within 5 cm of the fall criterion (0.25 m).
  c.body_height = f.getDouble("body.height", c.body_height, 0.30, 0.48);
  c.body_lip_feedforward = f.getBool("body.lip_feedforward", c.body_lip_feedforward);
  c.body_xy_servo_to_support = f.getBool("body.xy_servo_to_support", c.body_xy_servo_to_support);
  // [estimator]
  c.estimator.dt = f.getDouble("estimator.dt", c.estimator.dt, 1e-4, 0.1);
  c.estimator.mocap_cutoff_hz = f.getDouble("estimator.mocap_cutoff_hz", c.estimator.mocap_cutoff_hz, 0.1, 1e4);
  // [safety]
  c.safety.min_base_height = f.getDouble("safety.min_base_height", c.safety.min_base_height, 0.0, 1.0);
  c.safety.max_tilt = f.getDouble("safety.max_tilt", c.safety.max_tilt, 0.0, 3.2);
  c.safety.max_stance_foot_height =
      f.getDouble("safety.max_stance_foot_height", c.safety.max_stance_foot_height, 0.0, kInf);
  c.safety.damping_kd = f.getDouble("safety.damping_kd", c.safety.damping_kd, 0.0, 5.0);
  c.safety.damping_duration = f.getDouble("safety.damping_duration", c.safety.damping_duration, 0.0, 60.0);
}

LocomotionConfig loadLocomotionConfig(const std::string& path) {
  config::ConfigFile file = config::ConfigFile::load(path);
  LocomotionConfig c;
  readLocomotionConfig(file, c);
  file.requireAllConsumed();
  // Complete or refused: a deleted line must not bring back a default (gait.period's default makes Pat fall).
  file.requireAllPresent();
  return c;
}

}  // namespace rmpwbc::control
