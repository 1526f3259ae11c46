// Development probe: runs the full controller against the ODE simulation and prints a trace. Not a test.
// usage: locomotion_probe duration step(0/1) truth(0/1) push_force_N config_path push_time
// env: EVERY=n (trace interval, ticks), ABD / KNEE (initial hip abduction / knee, rad), PUSHX (push along x, N)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "test/support/probe_arguments.hpp"

using rmpwbc::sim::Pat;

int main(int argc, char** argv) {
  const rmpwbc::test::ProbeArguments args(argc, argv, "locomotion_probe",
                                          "[duration step(0/1) truth(0/1) push_force_N config_path push_time]", 0, 6);
  const double duration = args.real(1, 3.0, "duration");
  if (!(duration > 0.0 && duration <= 3600.0)) args.fail("duration must lie in (0, 3600] s");
  const bool step = args.real(2, 1.0, "step") != 0.0;
  const bool truth = args.real(3, 0.0, "truth") != 0.0;
  const double push = args.real(4, 0.0, "push_force_N");
  const char* cfg = args.text(5, "sim_host/config/pat.cfg");
  const double push_time = args.real(6, 1.4, "push_time");
  rmpwbc::sim::StandingPosture posture;
  posture.abduction = args.environment("ABD", posture.abduction);
  posture.knee = args.environment("KNEE", posture.knee);
  const Pat::ConfigVector q = rmpwbc::sim::standingConfiguration(posture);
  std::printf("initial abduction %.3f hip %.3f knee %.3f base z %.3f\n", q[7], q[8], q[9], q[2]);
  auto sim = rmpwbc::sim::makePatSimulation(q);
  const double push_x = args.environment("PUSHX", 0.0);
  if (push != 0.0 || push_x != 0.0) sim->addBasePush({Eigen::Vector3d(push_x, push, 0), push_time, 0.02});
  auto controller = std::make_unique<rmpwbc::sim::PatController>();
  rmpwbc::control::LocomotionConfig config;
  try {
    config = rmpwbc::control::loadLocomotionConfig(cfg);
  } catch (const std::exception& e) {
    args.fail(e.what());
  }
  if (const char* err = controller->setConfig(config)) {
    std::printf("config error: %s\n", err);
    return 1;
  }
  bool commanded = false;
  const double every_ticks = args.environment("EVERY", 25.0);
  if (!(every_ticks >= 1.0 && every_ticks <= 1e9)) args.fail("EVERY must be at least 1 tick");
  const int every = static_cast<int>(every_ticks);
  double max_dz = 0.0, max_yaw = 0.0, max_td = 0.0, max_xy = 0.0, max_tilt = 0.0;
  int touchdowns = 0;
  std::array<bool, 2> was_contact{true, true};
  sim->run(*controller, static_cast<std::int64_t>(duration / 0.002), [&](const auto& s, const auto&) {
    if (truth) controller->overrideState(s.q(), s.v());
    if (step && !commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    const auto& st = controller->status();
    if (s.time() > 0.5) {
      max_dz = std::max(max_dz, std::abs(s.q()[2] - config.body_height));
      max_xy = std::max(max_xy, std::hypot(s.q()[0], s.q()[1]));
      max_tilt = std::max(max_tilt, std::hypot(controller->stateEstimate().roll, controller->stateEstimate().pitch));
      max_yaw = std::max(max_yaw, std::abs(rmpwbc::sim::trueYaw(s)));
    }
    for (int f = 0; f < 2; ++f) {
      if (!was_contact[f] && st.in_contact[f]) {
        Pat::Data d{};
        Pat::updateKinematics(d, s.q(), s.v());
        Pat::computeFootKinematics(d);
        const double err = (d.foot_position[f] - st.swing_target[f]).head<2>().norm();
        max_td = std::max(max_td, err);
        ++touchdowns;
        if (std::getenv("TD")) std::printf("touchdown foot %d t=%.3f err %.3f target (%.3f %.3f)\n", f, s.time(), err,
                                           st.swing_target[f].x(), st.swing_target[f].y());
      }
      was_contact[f] = st.in_contact[f];
    }
    if (every > 0 && s.tick() % every == 0) {
      const auto& md = controller->modelData();
      std::printf("   feet L=(%.3f,%.3f,%.3f) R=(%.3f,%.3f,%.3f) refL=(%.3f,%.3f,%.3f) refR=(%.3f,%.3f,%.3f) com=(%.3f,%.3f,%.3f) vcom=(%.2f,%.2f) wz=%.2f\n",
                  md.foot_position[0].x(), md.foot_position[0].y(), md.foot_position[0].z(), md.foot_position[1].x(),
                  md.foot_position[1].y(), md.foot_position[1].z(), st.swing_reference[0].x(), st.swing_reference[0].y(),
                  st.swing_reference[0].z(), st.swing_reference[1].x(), st.swing_reference[1].y(),
                  st.swing_reference[1].z(), md.com_position.x(), md.com_position.y(), md.com_position.z(),
                  md.com_velocity.x(), md.com_velocity.y(), md.body_angular_velocity[0].z());
      const auto& e = controller->stateEstimate();
      std::printf("t=%.3f ph=%d z=%.3f(est %.3f) xy=(%.3f,%.3f) rpy=(%.2f,%.2f,%.2f) f=(%.1f,%.1f,%.1f | %.1f,%.1f,%.1f) mpc=(%.1f,%.1f,%.1f | %.1f,%.1f,%.1f) qp=%d res=%.2g safety=%d/%s tau=(%.1f %.1f %.1f %.1f %.1f %.1f) dmin=%.3f\n",
                  s.time(), static_cast<int>(st.phase), s.q()[2], e.base_position.z(), s.q()[0], s.q()[1], e.roll,
                  e.pitch, e.yaw, st.wbc_force[0].x(), st.wbc_force[0].y(), st.wbc_force[0].z(), st.wbc_force[1].x(),
                  st.wbc_force[1].y(), st.wbc_force[1].z(), st.mpc_force[0].x(), st.mpc_force[0].y(),
                  st.mpc_force[0].z(), st.mpc_force[1].x(), st.mpc_force[1].y(), st.mpc_force[1].z(),
                  st.qp_iterations, st.floating_base_residual, static_cast<int>(st.safety),
                  rmpwbc::safety::toString(st.fault), s.lastCommands().joints[0].tau_ff,
                  s.lastCommands().joints[1].tau_ff, s.lastCommands().joints[2].tau_ff,
                  s.lastCommands().joints[3].tau_ff, s.lastCommands().joints[4].tau_ff,
                  s.lastCommands().joints[5].tau_ff, st.min_collision_distance);
    }
    if (controller->status().safety != rmpwbc::safety::SafetyState::kRunning && !std::getenv("KEEPGOING")) {
      std::printf("safety=1/%s at t=%.3f\n", rmpwbc::safety::toString(controller->status().fault), s.time());
      return false;
    }
    return s.q()[2] > 0.15;
  });
  const auto& col = sim->selfCollisions();
  for (int k = 0; k < col.storedEvents(); ++k) {
    const auto& ev = col.event(k);
    std::printf("collision t=%.3f..%.3f %s (%d) vs %s (%d) depth %.4f m\n", ev.time, ev.end_time, ev.name_a,
                ev.capsule_a, ev.name_b, ev.capsule_b, ev.max_penetration);
  }
  std::printf("end t=%.3f z=%.3f collisions=%d touchdowns=%d max|dz|=%.3f max|yaw|=%.3f max_td_err=%.3f "
              "max|xy|=%.3f max_tilt=%.3f\n",
              sim->time(), sim->q()[2], static_cast<int>(sim->selfCollisions().eventCount()), touchdowns, max_dz,
              max_yaw, max_td, max_xy, max_tilt);
  return 0;
}
