// Development probe (not a test): what the shank collision RMP does in a push's crossing step, tick by tick.
// usage: crossing_probe strategy force_N seed [config] [push_start_s] [duration_s] [max_distance_m]
//   push_start_s: default T2 of the configuration's gait, as pat-sim push derives it
//   strategy: baseline | proposed | no-avoidance (region and collision RMPs set as pat-sim push sets them)
// Runs the set-up of pat-sim push (pat_locomotion_scenario.cpp) and, on every single-support tick whose shank
// distance is below max_distance (default 0.12 m), prints one line "R ..." with (names in the header line "H"):
//   the distance x and rate xd, the approach speeds of the swing (a) and stance (b) shank witness points along the
//   normal, the collision RMP's acceleration and metric, the attractor's metric along x in the null space of the
//   higher tasks, the distance acceleration the RMP tree asks for without / with the collision RMP, after the
//   projection, after WBIC, the swing leg's joint torques (feed-forward, joint PD, applied, limits), and the
//   swing-foot reference against the foot.
// At the end, one "C" line per collision event of the simulator's detector and "TD" lines per touchdown.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <numbers>
#include <string>

#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/geometry/capsule_distance.hpp"
#include "firmware/rmp/collision_rmp.hpp"
#include "firmware/rmp/distance_task_map.hpp"
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"
#include "firmware/wbc/projected_rmp_pullback.hpp"
#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "test/support/probe_arguments.hpp"

using rmpwbc::sim::Pat;

namespace {

rmpwbc::geometry::Capsule worldCapsule(const Pat::Data& d, int index) {
  const auto& c = Pat::kDescription.capsules[static_cast<std::size_t>(index)];
  const auto b = static_cast<std::size_t>(c.body);
  const Eigen::Vector3d p0(c.p0[0], c.p0[1], c.p0[2]), p1(c.p1[0], c.p1[1], c.p1[2]);
  return {d.body_position[b] + d.body_rotation[b] * p0, d.body_position[b] + d.body_rotation[b] * p1, c.radius};
}

}  // namespace

int main(int argc, char** argv) {
  const rmpwbc::test::ProbeArguments args(
      argc, argv, "crossing_probe", "strategy force_N seed [config] [push_start_s] [duration_s] [max_distance_m]", 3,
      7);
  const std::string strategy = argv[1];
  if (strategy != "baseline" && strategy != "proposed" && strategy != "no-avoidance") {
    args.fail("strategy must be baseline, proposed or no-avoidance, not '" + strategy + "'");
  }
  const double force = args.real(2, 0.0, "force_N");
  const std::uint64_t seed = args.integer(3, 1, "seed");
  const char* cfg = args.text(4, "sim_host/config/pat.cfg");
  // The default instant is pat-sim push's: T2 (mid right swing) of the configuration's own gait.
  const double push_start = args.real(5, rmpwbc::sim::defaultPushStart(cfg), "push_start_s");
  const double duration = args.real(6, push_start + 3.0, "duration_s");
  if (!(duration > 0.0 && duration <= 3600.0)) args.fail("duration must lie in (0, 3600] s");
  const double max_distance = args.real(7, 0.12, "max_distance_m");

  rmpwbc::control::LocomotionConfig config;
  try {
    config = rmpwbc::control::loadLocomotionConfig(cfg);
  } catch (const std::exception& e) {
    args.fail(e.what());
  }
  config.tvr.region.type = strategy == "baseline" ? rmpwbc::planning::SteppingRegionType::kConservative
                                                  : rmpwbc::planning::SteppingRegionType::kExtended;
  config.collision_avoidance = strategy != "no-avoidance";
  auto controller = std::make_unique<rmpwbc::sim::PatController>();
  if (const char* err = controller->setConfig(config)) {
    std::printf("config error: %s\n", err);
    return 1;
  }
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}), seed);
  const double a = 90.0 * std::numbers::pi / 180.0;
  if (force != 0.0) sim->addBasePush({force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), push_start, 0.02});

  const auto& rmp_params = config.wbc.collision;
  const int cap_l = config.collision_pairs[0].first;   // left shank
  const int cap_r = config.collision_pairs[0].second;  // right shank
  std::printf("H t foot prog x xd va_n vb_n s_swing t_stance wz_a wz_b a_col m_col m_att_x xdd_att xdd_cmd xdd_wbic "
              "tau_ff(abad,hip,knee) tau_pd tau_applied ref_err(x,y,z) foot_v(x,y,z) clamp\n");
  bool commanded = false;
  std::array<bool, 2> was_contact{true, true};
  sim->run(*controller, static_cast<std::int64_t>(duration / 0.002), [&](const auto& s, const auto&) {
    if (!commanded && s.time() >= 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    const auto& st = controller->status();
    Pat::Data truth{};
    Pat::updateKinematics(truth, s.q(), s.v());
    Pat::computeFootKinematics(truth);
    for (int f = 0; f < 2; ++f) {
      if (!was_contact[f] && st.in_contact[f] && st.safety == rmpwbc::safety::SafetyState::kRunning) {
        std::printf("TD t=%.3f foot=%d at (%.3f %.3f) target (%.3f %.3f) other (%.3f %.3f)\n", s.time(), f,
                    truth.foot_position[f].x(), truth.foot_position[f].y(), st.swing_target[f].x(),
                    st.swing_target[f].y(), truth.foot_position[1 - f].x(), truth.foot_position[1 - f].y());
      }
      was_contact[f] = st.in_contact[f];
    }
    const int swing = !st.in_contact[0] ? 0 : (!st.in_contact[1] ? 1 : -1);
    if (swing < 0 || st.in_contact[1 - swing] == false) return s.q()[2] > 0.15;
    // The controller's own view (estimated state): its model data, hierarchy, RMP root.
    const auto& d = controller->modelData();
    const auto& wbc = controller->wholeBodyController();
    const auto& out = controller->wbcOutput();
    const int cap_swing = swing == 0 ? cap_l : cap_r;
    const int cap_stance = swing == 0 ? cap_r : cap_l;
    const auto cd = rmpwbc::geometry::capsuleDistance(worldCapsule(d, cap_swing), worldCapsule(d, cap_stance));
    if (cd.distance > max_distance) return s.q()[2] > 0.15;
    Pat::PointJacobian Ja, Jb;
    Eigen::Vector3d aa, ab;
    const int body_a = Pat::kDescription.capsules[static_cast<std::size_t>(cap_swing)].body;
    const int body_b = Pat::kDescription.capsules[static_cast<std::size_t>(cap_stance)].body;
    Pat::pointJacobian(d, body_a, cd.axis_a, Ja);
    Pat::pointJacobian(d, body_b, cd.axis_b, Jb);
    Pat::pointJdotQdot(d, body_a, cd.axis_a, aa);
    Pat::pointJdotQdot(d, body_b, cd.axis_b, ab);
    rmpwbc::rmp::DistanceTaskState<Pat::kNv> task;
    rmpwbc::rmp::evaluateDistanceTaskMap<Pat::kNv>(cd, Ja, Jb, aa, ab, d.v, rmp_params.include_normal_rate, task);
    const auto rmp = rmpwbc::rmp::evaluateCollisionRmp(task.x, task.xd, rmp_params);
    const double va_n = cd.normal.dot(Ja * d.v);
    const double vb_n = cd.normal.dot(Jb * d.v);

    // The collision leaf's share of the root (zero when the collision RMPs are off or beyond r).
    rmpwbc::rmp::NaturalRmp<Pat::kNv> root_collision;
    if (config.collision_avoidance && rmp.metric > 0.0) {
      rmpwbc::rmp::NaturalRmp<1> leaf;
      leaf.f(0) = rmp.force;
      leaf.M(0, 0) = rmp.metric;
      const Eigen::Matrix<double, 1, 1> jdot_qdot = Eigen::Matrix<double, 1, 1>::Constant(task.jdot_qdot);
      rmpwbc::rmp::pullbackAdd(leaf, task.J, jdot_qdot, root_collision);
    }
    rmpwbc::rmp::NaturalRmp<Pat::kNv> root_attractor = wbc.rootRmp();
    root_attractor.f -= root_collision.f;
    root_attractor.M -= root_collision.M;
    const auto& N = wbc.hierarchyNullSpace();
    const auto& qdd_k = wbc.hierarchyAcceleration();
    Pat::TangentVector qdd_att;
    rmpwbc::wbc::projectedRmpPullback<Pat::kNv>(qdd_k, N, root_attractor, wbc.config().rmp_pinv, qdd_att);
    // The attractor's metric along the distance in the realisable (projected) space: 1 / (J_x P^+ J_x^T).
    Eigen::Matrix<double, Pat::kNv, Pat::kNv> P = N.transpose() * root_attractor.M * N;
    P = 0.5 * (P + P.transpose()).eval();
    Eigen::Matrix<double, Pat::kNv, Pat::kNv> P_pinv;
    rmpwbc::rmp::symmetricPseudoInverse(P, P_pinv, wbc.config().rmp_pinv);
    const double jpj = (task.J * P_pinv * task.J.transpose())(0, 0);
    const double m_att_x = jpj > 1e-12 ? 1.0 / jpj : 0.0;
    const double xdd_att = (task.J * qdd_att)(0, 0) + task.jdot_qdot;
    const double xdd_cmd = (task.J * out.qdd_cmd)(0, 0) + task.jdot_qdot;
    const double xdd_wbic = (task.J * out.qdd)(0, 0) + task.jdot_qdot;

    const auto& cmd = s.lastCommands();
    const auto& sensors = s.lastSensors();
    double tau_ff[3], tau_pd[3], tau_app[3];
    bool clamp = false;
    for (int k = 0; k < 3; ++k) {
      const int j = 3 * swing + k;
      tau_ff[k] = cmd.joints[j].tau_ff;
      tau_pd[k] = cmd.joints[j].kp * (cmd.joints[j].q_des - sensors.joint_position[j]) +
                  cmd.joints[j].kd * (cmd.joints[j].qd_des - sensors.joint_velocity[j]);
      tau_app[k] = s.appliedTorques()[j];
      clamp = clamp || std::abs(cmd.joints[j].q_des - sensors.joint_position[j]) >=
                           config.wbc.max_joint_position_step - 1e-9;
    }
    const auto& ref = controller->wholeBodyCommand().swing_foot[static_cast<std::size_t>(swing)];
    const Eigen::Vector3d ref_err = ref.position - d.foot_position[swing];
    const Eigen::Vector3d foot_v = d.foot_jacobian[swing] * d.v;
    const auto& gs = controller->gaitState();
    std::printf("R %.3f %d %.2f %.4f %.3f %.3f %.3f %.2f %.2f %.3f %.3f %.1f %.3f %.3f %.1f %.1f %.1f "
                "%.2f,%.2f,%.2f %.2f,%.2f,%.2f %.2f,%.2f,%.2f %.3f,%.3f,%.3f %.2f,%.2f,%.2f %d\n",
                s.time(), swing, gs.phase_progress, task.x, task.xd, va_n, vb_n, cd.s, cd.t, cd.axis_a.z(),
                cd.axis_b.z(), config.collision_avoidance ? rmp.accel : 0.0,
                config.collision_avoidance ? rmp.metric : 0.0, m_att_x, xdd_att, xdd_cmd, xdd_wbic, tau_ff[0],
                tau_ff[1], tau_ff[2], tau_pd[0], tau_pd[1], tau_pd[2], tau_app[0], tau_app[1], tau_app[2],
                ref_err.x(), ref_err.y(), ref_err.z(), foot_v.x(), foot_v.y(), foot_v.z(), clamp ? 1 : 0);
    return s.q()[2] > 0.15;
  });
  const auto& col = sim->selfCollisions();
  for (int k = 0; k < col.storedEvents(); ++k) {
    const auto& ev = col.event(k);
    std::printf("C t=%.3f..%.3f %s vs %s depth %.4f m\n", ev.time, ev.end_time, ev.name_a, ev.name_b,
                ev.max_penetration);
  }
  std::printf("END t=%.3f fallen=%d collisions=%d\n", sim->time(), sim->fall().fallen() ? 1 : 0,
              static_cast<int>(col.eventCount()));
  return 0;
}
