#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace rmpwbc::sim::mc {

void validateCollisionSweep(const CollisionSweep& sweep) {
  if (sweep.alphas.empty()) throw std::invalid_argument("alphas: at least one value");
  if (sweep.methods.empty()) throw std::invalid_argument("methods: at least one of apf, cbf, rmp");
  for (double a : sweep.alphas)
    if (!std::isfinite(a) || a < 0.0 || a > 1e6) throw std::invalid_argument("alphas: each in [0, 1e6] 1/s");
  std::vector<double> sorted = sweep.alphas;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("alphas: duplicate value");
  for (std::size_t i = 0; i < sweep.methods.size(); ++i) {
    if (sweep.methods[i] == CollisionMethod::kNone)
      throw std::invalid_argument("methods: 'none' is always run once; list apf, cbf, rmp");
    for (std::size_t j = 0; j < i; ++j)
      if (sweep.methods[i] == sweep.methods[j]) throw std::invalid_argument("methods: duplicate method");
  }
  if (std::find(sweep.alphas.begin(), sweep.alphas.end(), sweep.top_view_alpha) == sweep.alphas.end())
    throw std::invalid_argument("top-view-alpha: must be one of the alphas");
}

std::vector<TrialSettings> collisionSweepTrials(const CollisionSweep& sweep) {
  std::vector<TrialSettings> trials;
  TrialSettings none = sweep.trial;
  none.method = CollisionMethod::kNone;
  none.alpha = 0.0;
  trials.push_back(none);
  for (CollisionMethod m : sweep.methods) {
    for (double a : sweep.alphas) {
      TrialSettings t = sweep.trial;
      t.method = m;
      t.alpha = a;
      trials.push_back(t);
    }
  }
  return trials;
}

std::vector<TrialResult> runCollisionSweep(const CollisionSweep& sweep, int threads, const SweepProgress& progress) {
  validateCollisionSweep(sweep);
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const std::vector<TrialSettings> trials = collisionSweepTrials(sweep);
  std::vector<TrialResult> results(trials.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex mutex;  // guards `error` and the progress callback
  const auto worker = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= trials.size()) return;
      try {
        results[i] = runTrial(trials[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop.store(true);
        return;
      }
      const std::size_t d = done.fetch_add(1) + 1;
      if (progress) {
        const std::lock_guard<std::mutex> lock(mutex);
        progress(d, trials.size());
      }
    }
  };
  const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(threads), trials.size());
  std::vector<std::thread> pool;
  pool.reserve(count);
  for (std::size_t t = 0; t < count; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace rmpwbc::sim::mc
