// Motion capture of the base: position of the base origin and its world-frame velocity (the mocap system's own
// differentiation and filtering folded into a white velocity error), with noise and latency.
//   position = p + n_p,   velocity = v + n_v,   delayed by `latency_ticks` samples.
// `period_ticks` > 1 models a capture rate below the control rate: a new sample every period_ticks ticks, the
// last one held in between (with its own, older timestamp so the controller can tell).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "firmware/io/sensor_frame.hpp"
#include "sim_host/sensors/delay_line.hpp"
#include "sim_host/sensors/gaussian_noise.hpp"

namespace rmpwbc::sim {

struct MocapSettings {
  int latency_ticks = 2;          // samples of delay (0..kMaxLatency)
  int period_ticks = 1;           // control ticks per capture (>= 1)
  double position_noise = 0.0005; // m per axis
  double velocity_noise = 0.01;   // m/s per axis
};

class MocapEmulator {
 public:
  static constexpr int kMaxLatency = 31;

  MocapEmulator(const MocapSettings& settings, std::uint64_t seed);

  void reset(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, std::int64_t time_ns);
  io::MocapSample sample(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, std::int64_t time_ns);
  [[nodiscard]] const MocapSettings& settings() const { return settings_; }

 private:
  io::MocapSample measure(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, std::int64_t time_ns);

  MocapSettings settings_;
  std::uint64_t seed_;
  GaussianNoise noise_;
  std::int64_t tick_ = 0;
  io::MocapSample held_;
  DelayLine<io::MocapSample, kMaxLatency + 1> line_;
};

}  // namespace rmpwbc::sim
