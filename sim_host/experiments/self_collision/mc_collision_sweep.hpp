// The paper's Fig. 6 sweep for Mini Cheetah's high-speed self-collision test: one trial without avoidance, then
// every method (APF, CBF, RMP) at every alpha (CBF a1 = a2 = alpha; APF and RMP Kp = 2 alpha), each trial a
// runTrial() of the same duration and seed. Trials run on worker threads; each writes only its own result slot,
// so the results (and the CSV) do not depend on the thread count (tested).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"
#include "sim_host/experiments/self_collision/mc_trial_pool.hpp"

namespace rmpwbc::sim::mc {

struct CollisionSweep {
  std::vector<double> alphas = {2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000};  // 1/s
  std::vector<CollisionMethod> methods = {CollisionMethod::kApf, CollisionMethod::kCbf, CollisionMethod::kRmp};
  TrialSettings trial{};        // duration, seed, manoeuvre, periods, parameters; method and alpha set per trial
  double top_view_alpha = 200;  // the alpha of the methods' Fig. 5 top views (must be one of `alphas`)
};

// Throws std::invalid_argument naming the field (empty lists, alpha < 0 or not finite, duplicates, top-view alpha
// not in the list, "none" among the methods: it is always run once).
void validateCollisionSweep(const CollisionSweep& sweep);

// Trial i: 0 is "none" (alpha 0), then methods in order, alphas in order within each method.
std::vector<TrialSettings> collisionSweepTrials(const CollisionSweep& sweep);

std::vector<TrialResult> runCollisionSweep(const CollisionSweep& sweep, int threads, const SweepProgress& progress = {});

}  // namespace rmpwbc::sim::mc
