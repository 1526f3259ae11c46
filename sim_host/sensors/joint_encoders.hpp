// Joint encoders for the direct-torque path (no CAN): quantized joint positions and velocities as a motor's
// encoder and its velocity estimate would give them. (On the MIT-mode path the emulated motors' reply frames do
// the quantization themselves, with the protocol's 16/12-bit scaling.)
//   position = step_q round(q / step_q),         step_q = 2 pi / (counts_per_motor_rev * gear_ratio)
//   velocity = step_v round((qd + n_v) / step_v)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "sim_host/sensors/gaussian_noise.hpp"

namespace rmpwbc::sim {

struct EncoderSettings {
  double counts_per_motor_revolution = 16384.0;  // 14-bit magnetic encoder on the rotor
  double velocity_step = 0.001;                  // rad/s, resolution of the velocity estimate (joint side)
  double velocity_noise = 0.005;                 // rad/s, white
};

inline double quantize(double x, double step) { return step > 0.0 ? step * std::round(x / step) : x; }

template <int kJoints>
class JointEncoders {
 public:
  using JointVector = Eigen::Matrix<double, kJoints, 1>;

  JointEncoders(const EncoderSettings& settings, const std::array<double, kJoints>& gear_ratios, std::uint64_t seed)
      : settings_(settings), seed_(seed), noise_(seed) {
    for (int j = 0; j < kJoints; ++j) {
      position_step_[j] = 2.0 * std::numbers::pi / (settings.counts_per_motor_revolution * gear_ratios[j]);
    }
  }

  void reset() { noise_.seed(seed_); }

  void measure(const JointVector& q, const JointVector& qd, JointVector& q_out, JointVector& qd_out) {
    for (int j = 0; j < kJoints; ++j) {
      q_out[j] = quantize(q[j], position_step_[j]);
      qd_out[j] = quantize(qd[j] + noise_.next(settings_.velocity_noise), settings_.velocity_step);
    }
  }

  [[nodiscard]] double positionStep(int joint) const { return position_step_[joint]; }

 private:
  EncoderSettings settings_;
  std::uint64_t seed_;
  GaussianNoise noise_;
  std::array<double, kJoints> position_step_{};
};

}  // namespace rmpwbc::sim
