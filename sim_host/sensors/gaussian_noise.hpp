// Seeded Gaussian noise whose stream is the same on every platform and standard library.
//
// std::normal_distribution is implementation-defined (libstdc++ and libc++ give different streams), so the
// simulator draws from std::mt19937_64 (whose output is fixed by the standard) and converts with its own
// Box-Muller transform. Same seed, same stream, bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace rmpwbc::sim {

// A seed for one named stream of a run (e.g. the IMU's) from the run's seed: splitmix64 of both, so streams of
// one run are unrelated and each depends only on (run seed, stream).
constexpr std::uint64_t deriveSeed(std::uint64_t run_seed, std::uint64_t stream) {
  std::uint64_t z = run_seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 0) : engine_(seed) {}

  void seed(std::uint64_t s) {
    engine_.seed(s);
    has_spare_ = false;
  }

  // A standard normal sample.
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1): 53-bit uniforms from the engine's raw output.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  double next(double standard_deviation) { return standard_deviation * next(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rmpwbc::sim
