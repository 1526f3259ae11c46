// The tuning's search: which settings of each method are tried on the training seeds.
//
//   APF        a grid: kp x range.
//   CBF        a coarse alpha grid for each variant (hard rows for every pair at every distance, as originally;
//              slack-relaxed rows for pairs within an activation distance, as practice uses it, at three
//              distances), then a fine grid around each variant's best (alpha x 2^(k/8), k = -3..3).
//   RMP        a seeded random search (9 parameters: a grid is out of reach), log-uniform within the ranges of
//              rmpSearchSpace() (r uniform): stage 1 over the whole box, stage 2 within a box a quarter of each
//              log-range wide around stage 1's selected setting. The same stage-1 draws are run with the
//              floating-base and with the fixed-base attractor metric (a paired ablation). The original
//              untuned setting (Pat's values, kp = 2 alpha over the original alphas) is tried as well.
// No optimisation library: the objective (collision time, tracking error over seeds) is piecewise constant
// where it matters (zero collision time) and the trials are independent, so a seeded random search on the
// existing thread pool is reproducible per seed and as good as a derivative-free local method here; Debian's
// NLopt would add a dependency for none of that.
//
// Every candidate starts from `base` (the run's parameters: config file and command line), so what is not
// searched (ld, the attractors, the slack penalties) is the run's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_params.hpp"

namespace rmpwbc::sim::mc {

struct Candidate {
  std::string variant;  // "none", "apf", "cbf", "cbf-slack", "rmp", "rmp-fixed-metric"
  collision::CollisionMethod method = collision::CollisionMethod::kNone;
  MethodParams params{};
  std::string stage;    // "baseline", "grid", "coarse", "fine", "original", "random", "refine"
};

struct SearchRange {
  const char* key;  // a methodParamKeys() key
  double lo, hi;
  bool log;
};

// The RMP's search ranges (what the tuning is allowed to choose from, with units in methodParamKeys()).
const std::vector<SearchRange>& rmpSearchSpace();

struct SearchSpec {
  std::vector<double> apf_kp = {200, 500, 1000, 2000, 4000, 8000, 16000};     // m/s^2
  std::vector<double> apf_range = {0.03, 0.05, 0.08};                         // m
  std::vector<double> cbf_alpha = {50, 100, 200, 300, 500, 700, 1000, 1500, 2000};  // 1/s, coarse
  std::vector<double> cbf_slack_activation = {0.03, 0.05, 0.1};               // m
  std::vector<double> original_alpha = {2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000};  // the untuned RMP
  int rmp_samples = 96;         // stage 1, per metric
  int rmp_refine_samples = 48;  // stage 2, per metric
  std::uint64_t search_seed = 1;
};
void validateSearchSpec(const SearchSpec& spec);

// Stage 1: none, the APF grid, the CBF coarse grids, the original RMP points, the RMP's random draws.
std::vector<Candidate> firstStageCandidates(const SearchSpec& spec, const MethodParams& base);
// Stage 2 around the selected candidates of stage 1: the CBF's fine grids (per variant, around `best` of that
// variant) and the RMP's refinement draws. `best` holds one selected candidate per variant.
std::vector<Candidate> secondStageCandidates(const SearchSpec& spec, const std::vector<Candidate>& best);

// The RMP draws of one stage: `count` settings within `space` (stage 1) or around `centre` (stage 2), from the
// stream (search_seed, stream). Public for the reproducibility test.
std::vector<MethodParams> rmpDraws(const MethodParams& base, int count, std::uint64_t search_seed,
                                   std::uint64_t stream, const MethodParams* centre);

}  // namespace rmpwbc::sim::mc
