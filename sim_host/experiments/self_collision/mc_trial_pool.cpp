#include "sim_host/experiments/self_collision/mc_trial_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace rmpwbc::sim::mc {

std::vector<TrialResult> runTrials(const std::vector<TrialSettings>& trials, int threads,
                                   const SweepProgress& progress, const std::function<void(TrialResult&)>& keep) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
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
        if (keep) keep(results[i]);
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
