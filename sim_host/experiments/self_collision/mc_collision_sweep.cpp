#include "sim_host/experiments/self_collision/mc_collision_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
      setAlpha(t, a);  // the paper's coupling on the sweep's other parameters
      trials.push_back(t);
    }
  }
  return trials;
}

std::vector<TrialResult> runCollisionSweep(const CollisionSweep& sweep, int threads, const SweepProgress& progress) {
  validateCollisionSweep(sweep);
  return runTrials(collisionSweepTrials(sweep), threads, progress);
}

}  // namespace rmpwbc::sim::mc
