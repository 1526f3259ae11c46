#include "sim_host/sensors/mocap_emulator.hpp"

#include <stdexcept>

namespace rmpwbc::sim {

MocapEmulator::MocapEmulator(const MocapSettings& settings, std::uint64_t seed)
    : settings_(settings), seed_(seed), noise_(seed) {
  if (settings.latency_ticks < 0 || settings.latency_ticks > kMaxLatency) {
    throw std::invalid_argument("mocap latency_ticks out of range [0, 31]");
  }
  if (settings.period_ticks < 1) throw std::invalid_argument("mocap period_ticks must be >= 1");
  reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
}

void MocapEmulator::reset(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, std::int64_t time_ns) {
  noise_.seed(seed_);
  tick_ = 0;
  held_ = measure(position, velocity, time_ns);
  line_.reset(held_);
}

io::MocapSample MocapEmulator::measure(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                       std::int64_t time_ns) {
  io::MocapSample s;
  for (int k = 0; k < 3; ++k) {
    s.position[k] = position[k] + noise_.next(settings_.position_noise);
    s.velocity[k] = velocity[k] + noise_.next(settings_.velocity_noise);
  }
  s.timestamp_ns = time_ns;
  s.valid = true;
  return s;
}

io::MocapSample MocapEmulator::sample(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                      std::int64_t time_ns) {
  if (tick_ % settings_.period_ticks == 0) held_ = measure(position, velocity, time_ns);
  ++tick_;
  line_.push(held_);
  return line_.delayed(settings_.latency_ticks);
}

}  // namespace rmpwbc::sim
