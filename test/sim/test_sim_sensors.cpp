// Sensor emulators: seeded streams, statistics, latency, quantization.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim_host/sensors/delay_line.hpp"
#include "sim_host/sensors/gaussian_noise.hpp"
#include "sim_host/sensors/imu_emulator.hpp"
#include "sim_host/sensors/joint_encoders.hpp"
#include "sim_host/sensors/mocap_emulator.hpp"

namespace rmpwbc::sim {
namespace {

std::vector<double> imuStream(std::uint64_t seed, int n) {
  ImuEmulator imu(ImuSettings{}, seed);
  ImuTruth truth;
  truth.specific_force = Eigen::Vector3d(0, 0, 9.81);
  imu.reset(truth, 0);
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    truth.angular_velocity = Eigen::Vector3d(std::sin(0.01 * i), 0.1, -0.2);
    const io::ImuSample s = imu.sample(truth, 2'000'000LL * i);
    out.insert(out.end(), s.angular_velocity.data(), s.angular_velocity.data() + 3);
    out.insert(out.end(), s.linear_acceleration.data(), s.linear_acceleration.data() + 3);
    out.insert(out.end(), s.orientation.coeffs().data(), s.orientation.coeffs().data() + 4);
  }
  return out;
}

TEST(GaussianNoise, SameSeedSameStreamAndUnitVariance) {
  GaussianNoise a(42), b(42), c(43);
  double sum = 0.0, sum2 = 0.0;
  bool differs = false;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.next();
    const double y = b.next();
    ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << "sample " << i;
    differs = differs || (c.next() != x);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  // The stream is a fixed function of the seed (mt19937_64 + our Box-Muller), the same on every platform.
  GaussianNoise d(42);
  const double first = d.next();
  GaussianNoise e(42);
  EXPECT_EQ(first, e.next());
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(1, 1));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(2, 0));
}

TEST(ImuEmulator, SameSeedGivesTheSameStream) {
  const auto a = imuStream(7, 500);
  const auto b = imuStream(7, 500);
  const auto c = imuStream(8, 500);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(ImuEmulator, NoiseAndBiasHaveTheConfiguredSize) {
  ImuSettings s;
  s.gyro_bias_walk = 0.0;
  s.latency_ticks = 0;
  ImuEmulator imu(s, 3);
  ImuTruth truth;
  imu.reset(truth, 0);
  const Eigen::Vector3d bias = imu.gyroBias();
  double sum2 = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto m = imu.sample(truth, i);
    mean += m.angular_velocity;
    sum2 += (m.angular_velocity - bias).squaredNorm();
  }
  mean /= n;
  EXPECT_LT((mean - bias).norm(), 1e-4);                     // the bias is constant without the walk
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * n)), s.gyro_noise, 0.05 * s.gyro_noise);
}

TEST(ImuEmulator, LatencyDelaysByExactlyTheConfiguredTicks) {
  ImuSettings s;
  s.latency_ticks = 3;
  s.gyro_noise = s.gyro_bias = s.gyro_bias_walk = s.accel_noise = s.accel_bias = s.orientation_noise = 0.0;
  ImuEmulator imu(s, 1);
  ImuTruth truth;
  imu.reset(truth, 0);
  for (int i = 1; i <= 10; ++i) {
    truth.angular_velocity = Eigen::Vector3d(i, 0, 0);
    const auto m = imu.sample(truth, 1000LL * i);
    const int expected = std::max(0, i - 3);
    EXPECT_EQ(m.angular_velocity.x(), expected) << "tick " << i;
    EXPECT_EQ(m.timestamp_ns, expected == 0 ? 0 : 1000LL * expected);
  }
}

TEST(ImuEmulator, SpecificForceAtRestIsMinusGravityInTheBody) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d f = specificForce(r, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  EXPECT_LT((f - r.transpose() * Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-12);
}

TEST(MocapEmulator, SeededLatencyAndHold) {
  MocapSettings s;
  s.latency_ticks = 2;
  s.period_ticks = 2;
  s.position_noise = 0.0;
  s.velocity_noise = 0.0;
  MocapEmulator mocap(s, 9);
  mocap.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  std::vector<double> got;
  for (int i = 0; i < 8; ++i) {
    got.push_back(mocap.sample(Eigen::Vector3d(i, 0, 0), Eigen::Vector3d::Zero(), i).position.x());
  }
  // Captures at ticks 0, 2, 4, 6 (held in between), seen two ticks later.
  const std::vector<double> expected{0, 0, 0, 0, 2, 2, 4, 4};
  EXPECT_EQ(got, expected);

  MocapSettings noisy;
  MocapEmulator a(noisy, 5), b(noisy, 5);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.sample(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1), i);
    const auto y = b.sample(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1), i);
    ASSERT_EQ(x.position, y.position);
    ASSERT_EQ(x.velocity, y.velocity);
  }
}

TEST(JointEncoders, QuantizeToTheEncoderStep) {
  EncoderSettings s;
  s.velocity_noise = 0.0;
  JointEncoders<2> enc(s, {9.0, 14.0}, 1);
  const double step0 = 2.0 * std::numbers::pi / (16384.0 * 9.0);
  EXPECT_DOUBLE_EQ(enc.positionStep(0), step0);
  Eigen::Vector2d q(0.123456789, -1.0), qd(0.0104, -2.00049), qo, qdo;
  enc.measure(q, qd, qo, qdo);
  EXPECT_LE(std::abs(qo[0] - q[0]), 0.5 * step0 + 1e-15);
  EXPECT_NEAR(std::remainder(qo[0], step0), 0.0, 1e-12);
  EXPECT_NEAR(qdo[0], 0.010, 1e-12);
  EXPECT_NEAR(qdo[1], -2.000, 1e-12);
}

TEST(DelayLine, ClampsDelayAndPrimesOnReset) {
  DelayLine<int, 4> line;
  line.reset(-1);
  line.push(1);
  line.push(2);
  EXPECT_EQ(line.delayed(0), 2);
  EXPECT_EQ(line.delayed(1), 1);
  EXPECT_EQ(line.delayed(2), -1);
  EXPECT_EQ(line.delayed(99), line.delayed(3));
}

}  // namespace
}  // namespace rmpwbc::sim
