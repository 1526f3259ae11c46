// The simulator's MIT-CAN actuation path (HAL driver -> in-process CAN -> emulated motors -> replies): what the
// controller reads after a control interval is the joints' state at the end of that interval, and the torque
// the joints get is the MIT law of the command it wrote.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/motor_spec.hpp"
#include "sim_host/simulation/mit_bus_actuation.hpp"

namespace rmpwbc::sim {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// One count of the reply's 12-bit velocity field (rad/s, joint side) and of its 16-bit position field (rad).
double velocityCount(const hal::motor::JointMotorMap& m) {
  const auto& r = hal::motor::mitRanges(m.type);
  return (r.v_max - r.v_min) / 4095.0 / m.ratio;
}
double positionCount(const hal::motor::JointMotorMap& m) {
  const auto& r = hal::motor::mitRanges(m.type);
  return (r.p_max - r.p_min) / 65535.0 / m.ratio;
}

TEST(MitBusActuation, RepliesCarryTheStateAtTheEndOfTheInterval) {
  const auto mapping = hal::motor::patJointMapping();
  MitBusActuation<6> actuation(mapping);
  Vector6 q0;
  q0 << 0.14, -0.43, 0.91, -0.14, -0.43, 0.91;
  actuation.reset(q0, Vector6::Zero());
  io::CommandFrame<6> commands;
  for (auto& c : commands.joints) c.enable = true;  // zero gains and torque: a limp joint
  ASSERT_EQ(actuation.write(commands), ActuationStatus::kOk);

  // Two physics steps: the joints start at (q0, 0), pass (q1, qd1) and end at (q2, qd2), all far apart in
  // counts, so a reply built from any earlier state is told apart.
  Vector6 qd1, qd2;
  qd1 << 0.5, -0.4, 0.3, -0.2, 0.6, -0.7;
  qd2 << -1.0, 0.8, -0.6, 1.2, -0.9, 0.7;
  const Vector6 q1 = q0 + 0.001 * qd1;
  const Vector6 q2 = q1 + 0.001 * qd2;
  Vector6 tau;
  actuation.beginInterval();
  actuation.jointTorques(q0, Vector6::Zero(), 0.001, tau);
  actuation.jointTorques(q1, qd1, 0.001, tau);
  actuation.endInterval(q2, qd2);

  io::SensorFrame<6> frame;
  ASSERT_EQ(actuation.read(frame, q2, qd2), ActuationStatus::kOk);
  for (int j = 0; j < 6; ++j) {
    const auto& m = mapping[static_cast<std::size_t>(j)];
    EXPECT_NEAR(frame.joint_velocity[j], qd2[j], velocityCount(m)) << m.joint_name;
    EXPECT_NEAR(frame.joint_position[j], q2[j], positionCount(m)) << m.joint_name;
    EXPECT_GT(std::abs(frame.joint_velocity[j] - qd1[j]), 10.0 * velocityCount(m)) << m.joint_name;
  }
}

TEST(MitBusActuation, JointTorqueIsTheMitLawOfTheCommandMinusFriction) {
  const auto mapping = hal::motor::patJointMapping();
  motors::EmulatedMotorSettings motor_settings;
  motor_settings.joint_dry_friction = 0.0;
  motor_settings.joint_viscous_damping = 0.0;
  MitBusActuation<6> actuation(mapping, hal::motor::MotorBusSettings{}, motor_settings);
  Vector6 q0;
  q0 << 0.14, -0.43, 0.91, -0.14, -0.43, 0.91;
  actuation.reset(q0, Vector6::Zero());
  io::CommandFrame<6> commands;
  Vector6 qd;
  qd << 0.2, -0.1, 0.3, -0.25, 0.15, -0.05;
  for (int j = 0; j < 6; ++j) {
    auto& c = commands.joints[static_cast<std::size_t>(j)];
    c.enable = true;
    c.q_des = q0[j] + 0.02 * (j + 1);
    c.qd_des = 0.1;
    c.kp = 20.0;
    c.kd = 0.5;
    c.tau_ff = -3.0 + j;
  }
  ASSERT_EQ(actuation.write(commands), ActuationStatus::kOk);
  actuation.beginInterval();
  Vector6 tau;
  actuation.jointTorques(q0, qd, 0.0005, tau);
  for (int j = 0; j < 6; ++j) {
    const auto& c = commands.joints[static_cast<std::size_t>(j)];
    const double expected = c.kp * (c.q_des - q0[j]) + c.kd * (c.qd_des - qd[j]) + c.tau_ff;
    // Tolerance: the command fields' quantization (16-bit position, 12-bit gains, velocity and torque).
    EXPECT_NEAR(tau[j], expected, 0.05) << mapping[static_cast<std::size_t>(j)].joint_name;
  }
}

}  // namespace
}  // namespace rmpwbc::sim
