// The kinematic Kalman filter against a consistent synthetic motion: the base sways while both feet stay planted
// (joint angles from inverse kinematics), and the IMU reports the exact specific force and rate plus seeded noise.
#include "firmware/estimation/state_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "rmpwbc/robots/pat_model.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::estimation {
namespace {

using Pat = robots::Pat;

struct Pose {
  Eigen::Vector3d p, pd, pdd;
  double yaw, yaw_rate;
};

// Base sways in x, y and z and yaws slightly; a smooth, known trajectory with analytic derivatives.
Pose basePose(double t) {
  const double w = 2.0 * M_PI * 0.8;
  Pose pose;
  pose.p = Eigen::Vector3d(0.02 * std::sin(w * t), 0.015 * std::sin(1.3 * w * t), 0.44 + 0.01 * std::cos(w * t));
  pose.pd = Eigen::Vector3d(0.02 * w * std::cos(w * t), 0.015 * 1.3 * w * std::cos(1.3 * w * t),
                            -0.01 * w * std::sin(w * t));
  pose.pdd = Eigen::Vector3d(-0.02 * w * w * std::sin(w * t), -0.015 * 1.69 * w * w * std::sin(1.3 * w * t),
                             -0.01 * w * w * std::cos(w * t));
  pose.yaw = 0.05 * std::sin(w * t);
  pose.yaw_rate = 0.05 * w * std::cos(w * t);
  return pose;
}

// Joint angles that put both feet at `feet` for the given base pose (Newton on the foot Jacobians' joint columns).
Pat::JointVector solveLegs(const Pose& pose, const std::array<Eigen::Vector3d, 2>& feet, Pat::JointVector joints) {
  Pat::Data d{};
  Pat::ConfigVector q;
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()));
  for (int it = 0; it < 50; ++it) {
    q << pose.p, quat.coeffs(), joints;
    Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
    Pat::computeFootKinematics(d);
    double err = 0.0;
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3d e = feet[f] - d.foot_position[f];
      err += e.norm();
      const Eigen::Matrix3d J = d.foot_jacobian[f].block<3, 3>(0, 6 + 3 * f);
      joints.segment<3>(3 * f) += J.partialPivLu().solve(e);
    }
    if (err < 1e-12) break;
  }
  return joints;
}

TEST(StateEstimator, TracksASwayingBaseWithPlantedFeet) {
  const double dt = 0.002;
  EstimatorSettings settings;
  settings.dt = dt;
  StateEstimator<Pat> estimator(settings);
  std::mt19937_64 rng(20261213);
  std::normal_distribution<double> gyro_noise(0.0, 0.002), accel_noise(0.0, 0.05), encoder_noise(0.0, 1e-4);

  Pat::JointVector joints;
  joints << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  const Pose start = basePose(0.0);
  // Plant the feet where the standing posture puts them at the starting pose.
  Pat::Data d{};
  Pat::ConfigVector q0;
  q0 << start.p, Eigen::Quaterniond(Eigen::AngleAxisd(start.yaw, Eigen::Vector3d::UnitZ())).coeffs(), joints;
  Pat::updateKinematics(d, q0, Pat::TangentVector::Zero());
  Pat::computeFootKinematics(d);
  std::array<Eigen::Vector3d, 2> feet = {d.foot_position[0], d.foot_position[1]};
  feet[0].z() = 0.0;
  feet[1].z() = 0.0;
  joints = solveLegs(start, feet, joints);

  estimator.reset(start.p + Eigen::Vector3d(0.0, 0.0, 0.02));  // start 2 cm off in height
  io::SensorFrame<6> sensors;
  double max_position_error = 0.0, max_velocity_error = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * dt;
    const Pose pose = basePose(t);
    joints = solveLegs(pose, feet, joints);
    // Joint rates by differentiating the IK solution over a tiny interval (central difference).
    const double h = 1e-6;
    const Pat::JointVector ahead = solveLegs(basePose(t + h), feet, joints);
    const Pat::JointVector behind = solveLegs(basePose(t - h), feet, joints);
    const Pat::JointVector rates = (ahead - behind) / (2.0 * h);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    sensors.timestamp_ns = static_cast<std::int64_t>(t * 1e9);
    sensors.imu.orientation = Eigen::Quaterniond(R);
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order: last argument first.
    const double gyro_z = gyro_noise(rng);
    const double gyro_y = gyro_noise(rng);
    const double gyro_x = gyro_noise(rng);
    sensors.imu.angular_velocity = Eigen::Vector3d(0.0, 0.0, pose.yaw_rate) + Eigen::Vector3d(gyro_x, gyro_y, gyro_z);
    const double accel_z = accel_noise(rng);
    const double accel_y = accel_noise(rng);
    const double accel_x = accel_noise(rng);
    sensors.imu.linear_acceleration = R.transpose() * (pose.pdd + Eigen::Vector3d(0.0, 0.0, 9.81)) +
                                      Eigen::Vector3d(accel_x, accel_y, accel_z);
    sensors.imu.valid = true;
    for (int j = 0; j < 6; ++j) {
      sensors.joint_position[j] = joints[j] + encoder_noise(rng);
      sensors.joint_velocity[j] = rates[j];
    }
    const auto& e = estimator.update(sensors, {true, true});
    if (t > 0.5) {  // after the initial height error has been corrected
      max_position_error = std::max(max_position_error, (e.base_position - pose.p).norm());
      max_velocity_error = std::max(max_velocity_error, (e.base_velocity - pose.pd).norm());
    }
  }
  RecordProperty("max_position_error_mm", std::to_string(max_position_error * 1e3));
  std::printf("max position error %.3f mm, max velocity error %.3f mm/s\n", max_position_error * 1e3, max_velocity_error * 1e3);
  EXPECT_LT(max_position_error, 0.003);
  EXPECT_LT(max_velocity_error, 0.03);
  const auto& e = estimator.estimate();
  EXPECT_TRUE(e.initialized);
  // The model-convention state is consistent with the world-frame estimate.
  const Eigen::Quaterniond qe(e.q[6], e.q[3], e.q[4], e.q[5]);
  EXPECT_NEAR((qe.toRotationMatrix() * e.v.head<3>() - e.base_velocity).norm(), 0.0, 1e-12);
  EXPECT_NEAR((e.q.head<3>() - e.base_position).norm(), 0.0, 1e-15);
}

TEST(StateEstimator, PlannerVelocityIsTheLowPassedMocapVelocity) {
  EstimatorSettings settings;
  StateEstimator<Pat> estimator(settings);
  estimator.reset(Eigen::Vector3d(0, 0, 0.45));
  io::SensorFrame<6> sensors;
  sensors.joint_position << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  sensors.imu.linear_acceleration = Eigen::Vector3d(0, 0, 9.81);
  sensors.mocap.valid = true;
  sensors.mocap.velocity = Eigen::Vector3d::Zero();
  estimator.update(sensors, {true, true});
  sensors.mocap.velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
  // First-order low-pass at 50 Hz: after one time constant (3.18 ms) about 63 % of a step.
  const double tau = 1.0 / (2.0 * M_PI * settings.mocap_cutoff_hz);
  const int ticks = 200;
  double expected = 0.0;
  const double alpha = settings.dt / (settings.dt + tau);
  for (int k = 0; k < ticks; ++k) {
    estimator.update(sensors, {true, true});
    expected += alpha * (1.0 - expected);
    ASSERT_NEAR(estimator.estimate().planner_com_velocity.x(), expected, 1e-12);
  }
  EXPECT_NEAR(estimator.estimate().planner_com_velocity.x(), 1.0, 1e-6);
}

TEST(StateEstimator, UpdateAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable under sanitizers";
  StateEstimator<Pat> estimator;
  estimator.reset(Eigen::Vector3d(0, 0, 0.45));
  io::SensorFrame<6> sensors;
  sensors.joint_position << 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  sensors.imu.linear_acceleration = Eigen::Vector3d(0, 0, 9.81);
  test::AllocationScope scope;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 100; ++k) estimator.update(sensors, {true, k % 2 == 0});
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace rmpwbc::estimation
