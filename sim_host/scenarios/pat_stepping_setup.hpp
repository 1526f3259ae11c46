// The closed-loop set-up shared by pat-sim's locomotion scenarios, the locomotion tests and the development probe: Pat in the ODE simulation
// (HAL MotorBus, emulated MIT-mode motors), standing on both feet with the feet under the CoM, then stepping in
// place under the full controller. One place so that the test and the probe cannot drift apart.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>

#include "firmware/control/pat_locomotion_controller.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "rmpwbc/robots/pat_model.hpp"
#include "sim_host/simulation/mit_bus_actuation.hpp"
#include "sim_host/simulation/simulation.hpp"

namespace rmpwbc::sim {

using Pat = robots::Pat;
using PatSimulation = sim::Simulation<7, 10, 4, 2>;
using PatController = control::PatLocomotionController;

// Initial joint posture: hip abduction (rad, left leg; the right mirrors it), knee (rad). The hip flexion is
// solved so the feet sit under the CoM: a point-foot stance has no ankle to hold the CoM anywhere else.
struct StandingPosture {
  double abduction = 0.04;  // narrow stance (feet ~0.26 m apart): the first step starts from rest between the feet
  double knee = 1.2;
  double foot_clearance = 0.01;  // m, foot-centre height (the foot sphere's radius: touching the ground)
};

inline Pat::ConfigVector standingConfiguration(const StandingPosture& p) {
  Pat::ConfigVector q;
  q << 0, 0, 0.45, 0, 0, 0, 1, p.abduction, -0.46, p.knee, -p.abduction, -0.46, p.knee;
  Pat::Data d{};
  for (int it = 0; it < 20; ++it) {
    Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
    Pat::computeFootKinematics(d);
    Pat::computeCenterOfMass(d);
    const double err = d.foot_position[0].x() - d.com_position.x();
    const double dx_dhip = d.foot_jacobian[0](0, 7);
    if (std::abs(dx_dhip) < 1e-9) break;
    q[8] -= err / dx_dhip;
    q[11] = q[8];
  }
  Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
  Pat::computeFootKinematics(d);
  q[2] -= 0.5 * (d.foot_position[0].z() + d.foot_position[1].z()) - p.foot_clearance;
  return q;
}

inline std::unique_ptr<PatSimulation> makePatSimulation(const Pat::ConfigVector& q0, std::uint64_t seed = 1) {
  sim::SimulationSettings settings;
  settings.seed = seed;
  auto actuation = std::make_unique<sim::MitBusActuation<6>>(hal::motor::patJointMapping());
  auto s = std::make_unique<PatSimulation>(Pat::kDescription, settings, std::move(actuation));
  s->reset(q0, Pat::TangentVector::Zero());
  return s;
}

// Yaw of the simulated base (true state).
inline double trueYaw(const PatSimulation& s) {
  const Eigen::Quaterniond quat(s.q()[6], s.q()[3], s.q()[4], s.q()[5]);
  const Eigen::Matrix3d R = quat.normalized().toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace rmpwbc::sim
