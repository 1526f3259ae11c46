// Runs a list of Mini Cheetah trials on worker threads (the sweep's and the tuning's pool). Each worker takes the
// next trial index and writes only that result slot, so the results do not depend on the thread count (tested);
// the first exception stops the pool and is rethrown.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"

namespace rmpwbc::sim::mc {

using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

// Results in `trials` order. `keep` (optional) may drop a result's bulky parts (records) as soon as it is done.
std::vector<TrialResult> runTrials(const std::vector<TrialSettings>& trials, int threads,
                                   const SweepProgress& progress = {},
                                   const std::function<void(TrialResult&)>& keep = {});

}  // namespace rmpwbc::sim::mc
