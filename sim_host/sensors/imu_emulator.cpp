#include "sim_host/sensors/imu_emulator.hpp"

#include <stdexcept>

namespace rmpwbc::sim {

ImuEmulator::ImuEmulator(const ImuSettings& settings, std::uint64_t seed)
    : settings_(settings), seed_(seed), noise_(seed) {
  if (settings.latency_ticks < 0 || settings.latency_ticks > kMaxLatency) {
    throw std::invalid_argument("IMU latency_ticks out of range [0, 15]");
  }
  reset(ImuTruth{}, 0);
}

void ImuEmulator::reset(const ImuTruth& initial, std::int64_t time_ns) {
  noise_.seed(seed_);
  for (int k = 0; k < 3; ++k) gyro_bias_[k] = noise_.next(settings_.gyro_bias);
  for (int k = 0; k < 3; ++k) accel_bias_[k] = noise_.next(settings_.accel_bias);
  line_.reset(measure(initial, time_ns));
}

io::ImuSample ImuEmulator::measure(const ImuTruth& truth, std::int64_t time_ns) {
  io::ImuSample s;
  Eigen::Vector3d n_r;
  for (int k = 0; k < 3; ++k) n_r[k] = noise_.next(settings_.orientation_noise);
  const double angle = n_r.norm();
  const Eigen::Quaterniond error =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, n_r / angle)) : Eigen::Quaterniond::Identity();
  s.orientation = (truth.orientation * error).normalized();
  for (int k = 0; k < 3; ++k) {
    gyro_bias_[k] += noise_.next(settings_.gyro_bias_walk);
    s.angular_velocity[k] = truth.angular_velocity[k] + gyro_bias_[k] + noise_.next(settings_.gyro_noise);
    s.linear_acceleration[k] = truth.specific_force[k] + accel_bias_[k] + noise_.next(settings_.accel_noise);
  }
  s.timestamp_ns = time_ns;
  s.valid = true;
  return s;
}

io::ImuSample ImuEmulator::sample(const ImuTruth& truth, std::int64_t time_ns) {
  line_.push(measure(truth, time_ns));
  return line_.delayed(settings_.latency_ticks);
}

}  // namespace rmpwbc::sim
