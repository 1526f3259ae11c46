// ZYX Euler angles: recover (yaw, pitch, roll) from Rz(yaw) Ry(pitch) Rx(roll) away from gimbal lock, and stay
// finite at it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "firmware/estimation/euler_zyx.hpp"

namespace {

Eigen::Matrix3d rotationZyx(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(EulerZyx, RecoversTheAnglesOfRandomRotations) {
  const std::uint64_t seed = 77;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  const double pi = std::numbers::pi;
  std::uniform_real_distribution<double> yaw(-pi + 1e-6, pi - 1e-6), pitch(-0.5 * pi + 1e-3, 0.5 * pi - 1e-3),
      roll(-pi + 1e-6, pi - 1e-6);
  for (int i = 0; i < 10000; ++i) {
    const double y = yaw(rng);
    const double p = pitch(rng);
    const double r = roll(rng);
    const Eigen::Vector3d e = rmpwbc::estimation::eulerZyx(rotationZyx(y, p, r));
    ASSERT_NEAR(e.x(), y, 1e-9) << i;
    ASSERT_NEAR(e.y(), p, 1e-9) << i;
    ASSERT_NEAR(e.z(), r, 1e-9) << i;
  }
}

TEST(EulerZyx, FiniteAtGimbalLockAndForRoundingOutsideTheDomain) {
  Eigen::Matrix3d R = rotationZyx(0.3, 0.5 * std::numbers::pi, 0.2);
  R(2, 0) = -1.0 - 1e-15;  // rounding just outside asin's domain
  const Eigen::Vector3d e = rmpwbc::estimation::eulerZyx(R);
  EXPECT_TRUE(e.allFinite());
  EXPECT_DOUBLE_EQ(e.y(), 0.5 * std::numbers::pi);
}

}  // namespace
