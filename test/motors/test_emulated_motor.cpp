// The emulated MIT-mode motor controller: protocol behaviour (modes, set-zero, the remembered command, quantized
// replies) and physics (PD law, torque saturation, back-EMF limit, joint friction, a driven inertia's step
// response against the closed-form solution).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "hal/can/can_frame.hpp"
#include "hal/motor/joint_mapping.hpp"
#include "hal/motor/mit_protocol.hpp"
#include "sim_host/motors/emulated_motor.hpp"
#include "test/support/allocation_counter.hpp"

namespace {

using namespace rmpwbc::hal::motor;
using rmpwbc::hal::can::CanFrame;
using rmpwbc::sim::motors::EmulatedMotor;
using rmpwbc::sim::motors::EmulatedMotorSettings;

JointMotorMap directJoint(MotorType type, std::uint16_t id = 1) { return {"j", id, type, 1, 1.0, 0.0}; }

EmulatedMotorSettings frictionless() {
  EmulatedMotorSettings s;
  s.joint_viscous_damping = 0.0;
  s.joint_dry_friction = 0.0;
  return s;
}

void sendSpecial(EmulatedMotor& motor, SpecialCommand special) {
  CanFrame f;
  ASSERT_EQ(packSpecial(motor.mapping().motor_id, special, f), CodecError::kNone);
  motor.handleFrame(f);
}

void sendCommand(EmulatedMotor& motor, const MitCommand& c) {
  CanFrame f;
  ASSERT_TRUE(packCommand(motor.mapping().motor_id, c, motor.spec().ranges, f).ok());
  motor.handleFrame(f);
}

int drainReplies(EmulatedMotor& motor) {
  CanFrame f;
  int n = 0;
  while (motor.popReply(f)) ++n;
  return n;
}

TEST(EmulatedMotor, AppliesNoTorqueOutsideMotorModeAndRemembersTheLastCommand) {
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, 3.0});  // rest mode: answered, not taken
  EXPECT_EQ(motor.step(0.0, 0.0, 1e-3), 0.0);
  EXPECT_EQ(motor.lastCommand().t_ff, 0.0);

  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, 3.0});
  EXPECT_NEAR(motor.step(0.0, 0.0, 1e-3), 3.0, 0.005);

  sendSpecial(motor, SpecialCommand::kExitMotorMode);
  EXPECT_EQ(motor.step(0.0, 0.0, 1e-3), 0.0);
  // Re-enabled, it resumes the remembered command at once: the data sheet's quirk.
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  EXPECT_NEAR(motor.step(0.0, 0.0, 1e-3), 3.0, 0.005);
  // Every frame taken is answered once (two commands, enter, exit, enter).
  EXPECT_EQ(drainReplies(motor), 5);
  EXPECT_EQ(drainReplies(motor), 0);
}

TEST(EmulatedMotor, PdLawUsesTheDecodedCommandOnTheOutputShaft) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  for (int i = 0; i < 200; ++i) {
    MitCommand c;
    c.p_des = u(rng);
    c.v_des = u(rng);
    c.kp = 5.0 + 4.0 * u(rng);
    c.kd = 0.5 + 0.4 * u(rng);
    c.t_ff = u(rng);
    sendCommand(motor, c);
    const double q = 0.2 * u(rng);
    const double qd = 0.5 * u(rng);
    const double tau = motor.step(q, qd, 1e-3);
    const MitCommand& d = motor.lastCommand();
    const double expected = d.kp * (d.p_des - q) + d.kd * (d.v_des - qd) + d.t_ff;
    ASSERT_LT(std::abs(expected), 17.0);  // well inside the limits: no saturation in this test
    EXPECT_NEAR(tau, expected, 1e-9);
  }
}

TEST(EmulatedMotor, TorqueIsHeldBetweenTheMotorsControlInstants) {
  EmulatedMotorSettings s = frictionless();
  s.control_period = 1e-4;  // 10 kHz motor loop, stepped at 100 kHz
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), s);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  sendCommand(motor, {0.0, 0.0, 10.0, 0.0, 0.0});
  const double kp = motor.lastCommand().kp, p_des = motor.lastCommand().p_des, t_ff = motor.lastCommand().t_ff;
  int updates = 0;
  double held = motor.step(0.0, 0.0, 1e-5);
  for (int i = 1; i <= 100; ++i) {
    const double q = 1e-3 * i;
    const double tau = motor.step(q, 0.0, 1e-5);
    if (tau != held) {
      ++updates;
      EXPECT_NEAR(tau, kp * (p_des - q) + t_ff, 1e-12);  // recomputed from the state at that instant
      held = tau;
    }
  }
  EXPECT_NEAR(updates, 10, 1);  // 1 ms at 10 kHz
}

TEST(EmulatedMotor, TorqueSaturatesAtThePeakTorqueOfEachMotorAndThroughTheBelt) {
  struct Case {
    JointMotorMap map;
    double joint_peak;
  } cases[] = {{directJoint(MotorType::kAk80_9), 18.0},
               {directJoint(MotorType::kAk60_6), 9.0},
               {{"knee", 3, MotorType::kAk80_9, 1, kPatKneeBeltRatio, 0.0}, 28.0},
               {{"knee_r", 6, MotorType::kAk80_9, -1, kPatKneeBeltRatio, 0.0}, 28.0},
               {directJoint(MotorType::kMiniCheetah), 18.0}};
  for (const Case& c : cases) {
    EmulatedMotor motor(c.map, frictionless());
    sendSpecial(motor, SpecialCommand::kEnterMotorMode);
    sendCommand(motor, {0.0, 0.0, 500.0, 0.0, 0.0});  // huge stiffness
    EXPECT_NEAR(motor.step(-1.0, 0.0, 1e-3), c.joint_peak, 1e-9) << c.map.joint_name;
    EXPECT_NEAR(motor.step(1.0, 0.0, 1e-3), -c.joint_peak, 1e-9) << c.map.joint_name;
  }
}

TEST(EmulatedMotor, BackEmfLimitsTheTorqueAtSpeed) {
  const MotorSpec& spec = motorSpec(MotorType::kAk80_9);
  const double n = spec.gear_ratio, kt = spec.torque_constant, r = spec.winding_resistance, v_bus = 24.0;
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, 18.0});  // ask for the peak forward torque
  const double no_load_speed = v_bus / (kt * n);    // output rad/s where the supply cannot push any current
  for (double fraction : {0.0, 0.5, 0.9, 0.97, 1.0, 1.1}) {
    const double speed = fraction * no_load_speed;
    const double supply_limited = kt * n * (v_bus - kt * n * speed) / r;  // (V - Ke w)/R through Kt and gear
    const double expected = std::min(spec.peakOutputTorque(), supply_limited);
    EXPECT_NEAR(motor.step(0.0, speed, 1e-3), expected, 1e-9) << "speed " << speed;
  }
  // Braking (torque against the motion) is not limited by the supply below the peak.
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, -18.0});
  EXPECT_NEAR(motor.step(0.0, 0.9 * no_load_speed, 1e-3), -18.0, 1e-9);
  // Above the no-load speed even a forward command brakes.
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, 18.0});
  EXPECT_LT(motor.step(0.0, 1.1 * no_load_speed, 1e-3), 0.0);
  // The limit is symmetric in direction.
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, -18.0});
  EXPECT_NEAR(motor.step(0.0, -0.97 * no_load_speed, 1e-3),
              -kt * n * (v_bus - kt * n * 0.97 * no_load_speed) / r, 1e-9);
}

TEST(EmulatedMotor, JointFrictionIsViscousPlusRegularisedDry) {
  EmulatedMotorSettings s;  // defaults: 0.01 N m s/rad, 0.2 N m
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), s);  // rest mode: motor torque zero
  EXPECT_NEAR(motor.step(0.0, 2.0, 1e-3), -(0.01 * 2.0 + 0.2 * std::tanh(2.0 / 0.05)), 1e-12);
  EXPECT_NEAR(motor.step(0.0, -3.0, 1e-3), 0.01 * 3.0 + 0.2 * std::tanh(3.0 / 0.05), 1e-12);
  EXPECT_EQ(motor.step(0.0, 0.0, 1e-3), 0.0);
}

// A joint of inertia J driven by the motor's PD law, integrated finely, against the closed-form underdamped
// step response of J x'' + kd x' + kp x = kp p_des + t_ff.
TEST(EmulatedMotor, StepResponseOfADrivenInertiaMatchesTheClosedForm) {
  EmulatedMotorSettings s = frictionless();
  s.control_period = 1e-4;
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), s);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  const double target = 0.2;
  sendCommand(motor, {target, 0.0, 5.0, 0.2, 0.0});
  // The closed form uses the decoded command: t_ff = 0 arrives as +half a 12-bit step (4.4 mN m), which
  // shifts the equilibrium by t_ff / kp.
  const MitCommand& d = motor.lastCommand();
  const double kp = d.kp, kd = d.kd, x_ref = d.p_des + d.t_ff / kp;
  ASSERT_GT(d.t_ff, 0.0);
  const double inertia = 0.01;
  const double wn = std::sqrt(kp / inertia);
  const double zeta = kd / (2.0 * std::sqrt(kp * inertia));
  ASSERT_LT(zeta, 1.0);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);

  const double dt = 1e-5;
  double q = 0.0, qd = 0.0, max_error = 0.0, overshoot = 0.0;
  for (int i = 1; i <= 100000; ++i) {  // 1 s
    const double tau = motor.step(q, qd, dt);
    qd += dt * tau / inertia;  // semi-implicit Euler
    q += dt * qd;
    const double t = i * dt;
    const double exact =
        x_ref * (1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) *
                                                                            std::sin(wd * t)));
    max_error = std::max(max_error, std::abs(q - exact));
    overshoot = std::max(overshoot, q - x_ref);
  }
  // Errors: the 10 kHz zero-order hold of the motor and the integrator, both O(dt).
  EXPECT_LT(max_error, 2e-3 * x_ref / 0.2);
  const double expected_overshoot = x_ref * std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(overshoot, expected_overshoot, 2e-3);
  EXPECT_NEAR(q, x_ref, 1e-3);
}

TEST(EmulatedMotor, DryFrictionLeavesAPositionDeadBandOfFrictionOverStiffness) {
  EmulatedMotorSettings s;  // with joint friction
  s.control_period = 1e-4;
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), s);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  sendCommand(motor, {0.3, 0.0, 2.0, 0.05, 0.0});
  const double kp = motor.lastCommand().kp;
  double q = 0.0, qd = 0.0;
  const double dt = 1e-5, inertia = 0.01;
  for (int i = 0; i < 300000; ++i) {
    const double tau = motor.step(q, qd, dt);
    qd += dt * tau / inertia;
    q += dt * qd;
  }
  EXPECT_LE(std::abs(q - motor.lastCommand().p_des), 0.2 / kp + 1e-3);
  EXPECT_LT(std::abs(qd), 0.05);
}

TEST(EmulatedMotor, RepliesAreQuantizedMotorSideValues) {
  const JointMotorMap knee{"knee", 3, MotorType::kAk80_9, -1, kPatKneeBeltRatio, 0.0};
  EmulatedMotor motor(knee, frictionless());
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  sendCommand(motor, {0.0, 0.0, 0.0, 0.0, 2.0});
  motor.step(0.8, -1.5, 1e-3);
  CanFrame f;
  ASSERT_TRUE(motor.popReply(f));  // the enter frame's reply
  MitReply reply;
  const MitRanges& r = mitRanges(MotorType::kAk80_9);
  ASSERT_EQ(unpackReplyFrom(f, 3, r, reply), CodecError::kNone);
  EXPECT_NEAR(reply.position, motorPositionFromJoint(knee, 0.8), quantizationStep(r.p_min, r.p_max, 16));
  EXPECT_NEAR(reply.velocity, motorVelocityFromJoint(knee, -1.5), quantizationStep(r.v_min, r.v_max, 12));
  EXPECT_NEAR(reply.torque, motor.outputTorque(), quantizationStep(r.t_min, r.t_max, 12));
  EXPECT_NEAR(jointTorqueFromMotor(knee, reply.torque), -2.0 * kPatKneeBeltRatio, 0.02);
  EXPECT_FALSE(reply.has_status);
}

TEST(EmulatedMotor, EightByteRepliesCarryTemperatureAndErrorCode) {
  EmulatedMotorSettings s = frictionless();
  s.reply_with_status = true;
  s.temperature = 41;
  EmulatedMotor motor(directJoint(MotorType::kAk60_6, 9), s);
  motor.setErrorCode(2);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  CanFrame f;
  ASSERT_TRUE(motor.popReply(f));
  MitReply reply;
  ASSERT_EQ(unpackReply(f, mitRanges(MotorType::kAk60_6), reply), CodecError::kNone);
  EXPECT_TRUE(reply.has_status);
  EXPECT_EQ(reply.temperature, 41);
  EXPECT_EQ(reply.error_code, 2);
}

TEST(EmulatedMotor, SetZeroMovesTheZeroAndSilencesTheMotorForItsBusyTime) {
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  motor.step(1.0, 0.0, 1e-3);
  sendSpecial(motor, SpecialCommand::kSetZero);
  EXPECT_TRUE(motor.busy());
  EXPECT_NEAR(motor.reportedPosition(), 0.0, 1e-12);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);  // ignored while busy
  EXPECT_FALSE(motor.motorMode());
  EXPECT_EQ(drainReplies(motor), 0);
  for (int i = 0; i < 1500; ++i) motor.step(1.0, 0.0, 1e-3);
  EXPECT_FALSE(motor.busy());
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  EXPECT_TRUE(motor.motorMode());
  motor.step(1.25, 0.0, 1e-3);
  EXPECT_NEAR(motor.reportedPosition(), 0.25, 1e-12);
  EXPECT_EQ(drainReplies(motor), 1);
}

TEST(EmulatedMotor, ReportedPositionWrapsAtTheProtocolRange) {
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  motor.step(13.0, 0.0, 1e-3);
  EXPECT_NEAR(motor.reportedPosition(), 13.0 - 25.0, 1e-12);
  motor.step(-12.75, 0.0, 1e-3);
  EXPECT_NEAR(motor.reportedPosition(), -12.75 + 25.0, 1e-12);
  motor.step(3.0, 0.0, 1e-3);
  EXPECT_NEAR(motor.reportedPosition(), 3.0, 1e-12);
}

TEST(EmulatedMotor, ASilentMotorLosesItsReplies) {
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  motor.setResponding(false);
  sendSpecial(motor, SpecialCommand::kEnterMotorMode);
  EXPECT_EQ(drainReplies(motor), 0);
  motor.setResponding(true);
  EXPECT_EQ(drainReplies(motor), 0);  // lost, not delayed
  EXPECT_TRUE(motor.motorMode());     // it still listens
}

TEST(EmulatedMotor, MalformedFramesAreIgnored) {
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), frictionless());
  CanFrame f;
  f.id = 1;
  f.dlc = 5;
  motor.handleFrame(f);
  EXPECT_EQ(motor.framesIgnored(), 1u);
  EXPECT_EQ(drainReplies(motor), 0);
}

TEST(EmulatedMotor, StepAndFrameHandlingAllocateNothing) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  EmulatedMotor motor(directJoint(MotorType::kAk80_9), EmulatedMotorSettings{});
  CanFrame command, reply;
  ASSERT_TRUE(packCommand(1, {0.1, 0.0, 5.0, 0.5, 0.1}, mitRanges(MotorType::kAk80_9), command).ok());
  CanFrame enter;
  ASSERT_EQ(packSpecial(1, SpecialCommand::kEnterMotorMode, enter), CodecError::kNone);
  double sink = 0.0;
  rmpwbc::test::AllocationScope scope;
  motor.handleFrame(enter);
  for (int i = 0; i < 1000; ++i) {
    motor.handleFrame(command);
    sink += motor.step(0.001 * i, 0.1, 5e-4);
    while (motor.popReply(reply)) sink += reply.data[1];
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
