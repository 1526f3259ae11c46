// An IMU with its on-board attitude filter, as the controller sees it through io::ImuSample.
//
// Per sample (one per control tick):
//   angular_velocity    = w_body + b_g + n_g,   b_g = b_g0 + random walk (b_g0 drawn once from the seed)
//   linear_acceleration = R^T (a_world - g) + b_a + n_a   (specific force, body frame)
//   orientation         = R exp([n_R]) ... a body-frame small-angle error of the unit's attitude filter
// then delayed by `latency_ticks` samples (fixed-size line). The sample's timestamp is the time it was taken.
// The IMU sits at the base frame origin with its axes along the body axes (a mounting offset would add lever-arm
// terms; Pat's IMU is on the body, near the origin).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "firmware/io/sensor_frame.hpp"
#include "sim_host/sensors/delay_line.hpp"
#include "sim_host/sensors/gaussian_noise.hpp"

namespace rmpwbc::sim {

struct ImuSettings {
  int latency_ticks = 1;                    // samples of delay (0..kMaxLatency)
  double gyro_noise = 0.003;                // rad/s, white, per sample
  double gyro_bias = 0.005;                 // rad/s, standard deviation of the initial bias per axis
  double gyro_bias_walk = 1e-5;             // rad/s per sample, random walk of the bias
  double accel_noise = 0.05;                // m/s^2, white, per sample
  double accel_bias = 0.05;                 // m/s^2, initial bias per axis
  double orientation_noise = 0.002;         // rad, small-angle error of the attitude output per axis
};

// The truth the IMU measures.
struct ImuTruth {
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  // body to world
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      // body frame
  Eigen::Vector3d specific_force{Eigen::Vector3d::Zero()};        // body frame, R^T (a - g)
};

class ImuEmulator {
 public:
  static constexpr int kMaxLatency = 15;

  ImuEmulator(const ImuSettings& settings, std::uint64_t seed);

  // Restarts the noise streams from the seed, draws the biases, and fills the delay line with `initial`.
  void reset(const ImuTruth& initial, std::int64_t time_ns);
  // Takes a sample of `truth` at `time_ns` and returns what the controller receives now.
  io::ImuSample sample(const ImuTruth& truth, std::int64_t time_ns);

  [[nodiscard]] const Eigen::Vector3d& gyroBias() const { return gyro_bias_; }
  [[nodiscard]] const Eigen::Vector3d& accelBias() const { return accel_bias_; }
  [[nodiscard]] const ImuSettings& settings() const { return settings_; }

 private:
  io::ImuSample measure(const ImuTruth& truth, std::int64_t time_ns);

  ImuSettings settings_;
  std::uint64_t seed_;
  GaussianNoise noise_;
  Eigen::Vector3d gyro_bias_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d accel_bias_{Eigen::Vector3d::Zero()};
  DelayLine<io::ImuSample, kMaxLatency + 1> line_;
};

// The specific force an accelerometer at the base origin measures: R^T (a_world - g_world).
inline Eigen::Vector3d specificForce(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& acceleration_world,
                                     const Eigen::Vector3d& gravity_world) {
  return rotation.transpose() * (acceleration_world - gravity_world);
}

}  // namespace rmpwbc::sim
