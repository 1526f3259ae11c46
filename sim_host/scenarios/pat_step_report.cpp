#include "sim_host/scenarios/pat_step_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "firmware/geometry/capsule_distance.hpp"

namespace rmpwbc::sim {
namespace {

// Pat's capsules (codegen/robots/pat.urdf): 0 left thigh, 1 left shank, 2 right thigh, 3 right shank.
constexpr int kLeftShankCapsule = 1;
constexpr int kRightShankCapsule = 3;

Eigen::Matrix2d headingRotation(double heading) {
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

// Largest tangential component against mu times the normal one (the pyramid per axis); 0 for an unloaded foot.
double frictionUse(const Eigen::Vector3d& f, double mu) {
  if (!(f.z() > 1e-6) || !(mu > 0.0)) return 0.0;
  return std::max(std::abs(f.x()), std::abs(f.y())) / (mu * f.z());
}

// The shanks' capsule distance from the true kinematics (whatever the controller's pairs: no-avoidance has none).
double shankDistance(const Pat::Data& d) {
  geometry::Capsule c[2];
  for (int k = 0; k < 2; ++k) {
    const auto& cd = Pat::kDescription.capsules[static_cast<std::size_t>(k == 0 ? kLeftShankCapsule : kRightShankCapsule)];
    const auto b = static_cast<std::size_t>(cd.body);
    c[k] = {d.body_position[b] + d.body_rotation[b] * Eigen::Vector3d(cd.p0[0], cd.p0[1], cd.p0[2]),
            d.body_position[b] + d.body_rotation[b] * Eigen::Vector3d(cd.p1[0], cd.p1[1], cd.p1[2]), cd.radius};
  }
  return geometry::capsuleDistance(c[0], c[1]).distance;
}

}  // namespace

void StepReportRecorder::observe(const PatSimulation& sim, const PatController& controller, const Pat::Data& truth) {
  const auto& st = controller.status();
  if (sim.fall().fallen() || st.safety != safety::SafetyState::kRunning) return;
  const double t = sim.time();
  const double heading = config_.tvr_heading_from_yaw ? controller.stateEstimate().yaw : 0.0;
  for (int f = 0; f < 2; ++f) {
    const int stance = 1 - f;
    if (was_contact_[f] && !st.in_contact[f]) {
      StepRecord s;
      s.foot = f;
      s.liftoff_time = t;
      s.stance = truth.foot_position[stance].head<2>();
      s.heading = heading;
      open_[f] = static_cast<int>(steps_.size());
      steps_.push_back(s);
    }
    if (open_[f] >= 0) {
      StepRecord& s = steps_[static_cast<std::size_t>(open_[f])];
      if (st.footstep_planned && !st.in_contact[f]) {
        const planning::TvrOutput& plan = controller.lastFootstepPlan();
        ++s.plans;
        s.plan_time = t;
        s.heading = heading;
        s.plan_com = controller.modelData().com_position.head<2>();
        s.plan_com_velocity = config_.tvr_model_com_velocity
                                  ? Eigen::Vector2d(controller.modelData().com_velocity.head<2>())
                                  : Eigen::Vector2d(controller.stateEstimate().planner_com_velocity.head<2>());
        s.predicted_switch_com = plan.switch_state.position;
        s.predicted_switch_velocity = plan.switch_state.velocity;
        s.unclamped_footstep = st.unclamped_footstep;
        s.footstep = st.swing_target[f].head<2>();
        s.clamped = st.footstep_clamped;
        s.footstep_offset = headingRotation(heading).transpose() * (s.footstep - s.stance);
        if (f == 1) s.footstep_offset.y() = -s.footstep_offset.y();
      }
      if (!st.in_contact[f]) {
        s.min_capsule_distance = std::min(s.min_capsule_distance, shankDistance(truth));
        if (st.active_collision_rmps > 0) ++s.collision_rmp_ticks;
        s.mpc_friction_use = std::max(s.mpc_friction_use, frictionUse(st.mpc_force[stance], config_.mpc.friction));
        s.wbc_friction_use =
            std::max(s.wbc_friction_use, frictionUse(st.wbc_force[stance], config_.wbc.friction_coefficient));
        for (int j = 0; j < Pat::kNumJoints; ++j) {
          const auto& body = Pat::kDescription.bodies[static_cast<std::size_t>(j + 1)];
          const double use = std::abs(sim.appliedTorques()[j]) / body.effort_limit;
          if (use > s.torque_use) {
            s.torque_use = use;
            s.torque_joint = j;
          }
          const double q = sim.q()[7 + j];
          const double margin = std::min(q - body.position_lower, body.position_upper - q);
          if (margin < s.joint_limit_margin) {
            s.joint_limit_margin = margin;
            s.limit_joint = j;
          }
        }
        s.max_swing_error = std::max(s.max_swing_error, (st.swing_reference[f] - truth.foot_position[f]).norm());
        s.min_base_height = std::min(s.min_base_height, sim.q()[2]);
        s.max_plan_deviation = std::max(s.max_plan_deviation, st.plan_deviation);
      } else {
        // Touchdown: the CoM's state about the foot that just landed.
        s.touchdown_time = t;
        s.landed = truth.foot_position[f].head<2>();
        s.landing_error = (s.landed - s.footstep).norm();
        const Eigen::Matrix2d r = headingRotation(heading);
        Eigen::Vector2d offset = r.transpose() * (s.landed - s.stance);
        s.own_side_offset = f == 0 ? offset.y() : -offset.y();
        s.crossed = s.own_side_offset < 0.0;
        s.com = truth.com_position;
        s.com_velocity = truth.com_velocity.head<2>();
        const double height = std::max(0.05, truth.com_position.z() - truth.foot_position[f].z());
        const double omega = std::sqrt(config_.tvr.gravity / height);
        const Eigen::Vector2d rel = r.transpose() * (s.com.head<2>() - s.landed);
        const Eigen::Vector2d vel = r.transpose() * s.com_velocity;
        s.capture_offset = rel + vel / omega;
        s.lateral_energy = 0.5 * vel.y() * vel.y() - 0.5 * omega * omega * rel.y() * rel.y();
        open_[f] = -1;
      }
    }
    was_contact_[f] = st.in_contact[f];
  }
}

void writeStepReportCsv(const std::vector<StepRecord>& steps, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + path);
  std::fprintf(out,
               "foot,liftoff_s,touchdown_s,stance_x_m,stance_y_m,heading_rad,plans,plan_s,plan_com_x_m,plan_com_y_m,"
               "plan_com_vx_mps,plan_com_vy_mps,predicted_switch_com_x_m,predicted_switch_com_y_m,"
               "predicted_switch_vx_mps,predicted_switch_vy_mps,unclamped_x_m,unclamped_y_m,footstep_x_m,"
               "footstep_y_m,clamped,offset_forward_m,offset_own_side_m,landed_x_m,landed_y_m,landing_error_m,"
               "landed_own_side_m,crossed,com_x_m,com_y_m,com_z_m,com_vx_mps,com_vy_mps,capture_forward_m,"
               "capture_lateral_m,lateral_energy_m2ps2,min_capsule_distance_m,collision_rmp_ticks,"
               "mpc_friction_use,wbc_friction_use,torque_use,torque_joint,joint_limit_margin_rad,limit_joint,"
               "max_swing_error_m,min_base_height_m,max_plan_deviation_mps\n");
  for (const StepRecord& s : steps) {
    std::fprintf(out,
                 "%s,%.3f,%.3f,%.4f,%.4f,%.4f,%d,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,"
                 "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.4f,%d,%.3f,%.3f,%.3f,%d,"
                 "%.4f,%d,%.4f,%.4f,%.4f\n",
                 s.foot == 0 ? "left" : "right", s.liftoff_time, s.touchdown_time, s.stance.x(), s.stance.y(),
                 s.heading, s.plans, s.plan_time, s.plan_com.x(), s.plan_com.y(), s.plan_com_velocity.x(),
                 s.plan_com_velocity.y(), s.predicted_switch_com.x(), s.predicted_switch_com.y(),
                 s.predicted_switch_velocity.x(), s.predicted_switch_velocity.y(), s.unclamped_footstep.x(),
                 s.unclamped_footstep.y(), s.footstep.x(), s.footstep.y(), s.clamped ? 1 : 0, s.footstep_offset.x(),
                 s.footstep_offset.y(), s.landed.x(), s.landed.y(), s.landing_error, s.own_side_offset,
                 s.crossed ? 1 : 0, s.com.x(), s.com.y(), s.com.z(), s.com_velocity.x(), s.com_velocity.y(),
                 s.capture_offset.x(), s.capture_offset.y(), s.lateral_energy, s.min_capsule_distance,
                 s.collision_rmp_ticks, s.mpc_friction_use, s.wbc_friction_use, s.torque_use, s.torque_joint,
                 s.joint_limit_margin, s.limit_joint, s.max_swing_error, s.min_base_height, s.max_plan_deviation);
  }
  if (std::fclose(out) != 0) throw std::runtime_error("cannot write " + path);
}

void printStepReport(const std::vector<StepRecord>& steps, double from, std::FILE* out) {
  static constexpr const char* kJoints[] = {"l_abad", "l_hip", "l_knee", "r_abad", "r_hip", "r_knee"};
  std::fprintf(out,
               "  steps (heading frame; own side: + away from the stance foot, - crossed; capture and energy about the "
               "landed foot)\n"
               "  foot   lift  touch plans  unclamped->footstep own-side  landed own-side err   com_vy  capture_y "
               "energy  dmin   rmp  fric mpc/wbc  torque        limit margin   swing_err  zmin   dev\n");
  for (const StepRecord& s : steps) {
    if (s.touchdown_time >= 0.0 && s.touchdown_time < from) continue;
    const Eigen::Matrix2d r = headingRotation(s.heading);
    const double side = s.foot == 0 ? 1.0 : -1.0;
    const double unclamped_own = side * (r.transpose() * (s.unclamped_footstep - s.stance)).y();
    std::fprintf(out,
                 "  %-5s %6.3f %6.3f %3d  %+6.3f -> %+6.3f%s      %+6.3f    %5.3f  %+5.2f  %+6.3f   %+6.3f  %5.3f  "
                 "%3d  %4.2f/%4.2f  %4.2f %-6s  %5.3f %-6s  %5.3f  %5.3f  %4.2f\n",
                 s.foot == 0 ? "left" : "right", s.liftoff_time, s.touchdown_time, s.plans, unclamped_own,
                 s.footstep_offset.y(), s.clamped ? "*" : " ", s.own_side_offset, s.landing_error,
                 (r.transpose() * s.com_velocity).y(), s.capture_offset.y(), s.lateral_energy,
                 s.min_capsule_distance > 1e8 ? 0.0 : s.min_capsule_distance, s.collision_rmp_ticks,
                 s.mpc_friction_use, s.wbc_friction_use, s.torque_use,
                 s.torque_joint >= 0 ? kJoints[s.torque_joint] : "-", s.joint_limit_margin > 1e8 ? 0.0 : s.joint_limit_margin,
                 s.limit_joint >= 0 ? kJoints[s.limit_joint] : "-", s.max_swing_error,
                 s.min_base_height > 1e8 ? 0.0 : s.min_base_height, s.max_plan_deviation);
  }
}

}  // namespace rmpwbc::sim
