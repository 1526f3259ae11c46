// Joint <-> motor conversions and Pat's mapping table.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hal/motor/joint_mapping.hpp"

namespace {

using namespace rmpwbc::hal::motor;

TEST(JointMapping, PatKneeGoesThroughTheBelt) {
  const auto pat = patJointMapping();
  int bad = 0;
  ASSERT_EQ(validateMapping(pat, bad), MappingError::kNone);
  const JointMotorMap& knee = pat[2];
  EXPECT_EQ(knee.type, MotorType::kAk80_9);
  EXPECT_DOUBLE_EQ(knee.ratio, 14.0 / 9.0);
  // joint = motor_output / (14/9) in position and velocity; joint torque = motor torque * 14/9.
  EXPECT_NEAR(jointPositionFromMotor(knee, 14.0 / 9.0), 1.0, 1e-15);
  EXPECT_NEAR(jointVelocityFromMotor(knee, 2.0 * 14.0 / 9.0), 2.0, 1e-15);
  EXPECT_NEAR(jointTorqueFromMotor(knee, 18.0), 28.0, 1e-12);  // the knee's peak joint torque
  EXPECT_EQ(pat[0].type, MotorType::kAk60_6);
  EXPECT_EQ(pat[1].type, MotorType::kAk80_9);
}

TEST(JointMapping, ConversionsAreInverseAndTheGainRulePreservesThePdLaw) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int direction : {1, -1}) {
    JointMotorMap m{"j", 1, MotorType::kAk80_9, direction, 14.0 / 9.0, 0.3};
    for (int i = 0; i < 100; ++i) {
      const double q = u(rng);
      const double qd = u(rng);
      const double tau = u(rng);
      const double q_des = u(rng);
      const double qd_des = u(rng);
      EXPECT_NEAR(jointPositionFromMotor(m, motorPositionFromJoint(m, q)), q, 1e-14);
      EXPECT_NEAR(jointVelocityFromMotor(m, motorVelocityFromJoint(m, qd)), qd, 1e-14);
      EXPECT_NEAR(jointTorqueFromMotor(m, motorTorqueFromJoint(m, tau)), tau, 1e-14);
      // The motor's PD law on motor-side values, mapped back to the joint, is the joint-side PD law.
      const double kp = 40.0, kd = 1.5;
      const double tau_motor =
          motorGainFromJoint(m, kp) * (motorPositionFromJoint(m, q_des) - motorPositionFromJoint(m, q)) +
          motorGainFromJoint(m, kd) * (motorVelocityFromJoint(m, qd_des) - motorVelocityFromJoint(m, qd)) +
          motorTorqueFromJoint(m, tau);
      EXPECT_NEAR(jointTorqueFromMotor(m, tau_motor), kp * (q_des - q) + kd * (qd_des - qd) + tau, 1e-12);
    }
  }
}

TEST(JointMapping, ValidationNamesTheProblemAndTheJoint) {
  auto pat = patJointMapping();
  int bad = 0;
  auto broken = pat;
  broken[4].motor_id = broken[1].motor_id;
  EXPECT_EQ(validateMapping(broken, bad), MappingError::kDuplicateId);
  EXPECT_EQ(bad, 4);
  broken = pat;
  broken[2].direction = 0;
  EXPECT_EQ(validateMapping(broken, bad), MappingError::kBadDirection);
  EXPECT_EQ(bad, 2);
  broken = pat;
  broken[5].ratio = -1.0;
  EXPECT_EQ(validateMapping(broken, bad), MappingError::kBadRatio);
  broken = pat;
  broken[0].motor_id = 0;
  EXPECT_EQ(validateMapping(broken, bad), MappingError::kBadMotorId);
  broken = pat;
  broken[3].zero_offset = std::nan("");
  EXPECT_EQ(validateMapping(broken, bad), MappingError::kBadOffset);
  EXPECT_STRNE(toString(MappingError::kBadRatio), toString(MappingError::kNone));
}

}  // namespace
