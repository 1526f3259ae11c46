// The tuned comparison of Mini Cheetah's self-collision experiment (mc-sim collision-tune, make collision-tune):
//
//   1. stage 1 of the search (mc_collision_search.hpp) on the training seeds, every candidate on every seed;
//   2. per variant (apf, cbf, cbf-slack, rmp, rmp-fixed-metric) the selection rule (mc_collision_selection.hpp)
//      picks a setting; stage 2 refines around it (CBF fine alpha grid, RMP local random draws) and the rule
//      picks again over both stages;
//   3. every variant's chosen setting (and none) on the held-out seeds: with the torque limits known to all
//      methods (as tuned) and to none; at the manoeuvre periods of the ablation; and Fig. 6 redrawn around the
//      chosen settings (each method's primary gain over the original alphas, the rest as chosen); and the chosen
//      RMP with one parameter (or one group: the damping, the metric) at a time set back to its untuned value,
//      which says which parameter the tuned RMP's result rests on.
//
// Training and held-out seeds come from SeedSplit (disjoint by construction). What a seed varies:
// tuningVariation(). The tuning runs with the torque limits known to all methods.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_search.hpp"
#include "sim_host/experiments/self_collision/mc_collision_selection.hpp"
#include "sim_host/experiments/self_collision/mc_seed_split.hpp"
#include "sim_host/experiments/self_collision/mc_trial_pool.hpp"

namespace rmpwbc::sim::mc {

// What a seed varies in the tuning and the held-out runs (stated ranges): initial joint angles +-0.02 rad and
// rates +-0.5 rad/s, noise on the controller's joint angles (sd 0.2 mrad) and rates (sd 0.05 rad/s), the
// manoeuvre's start phase +-0.3 rad (every pair stays apart at the start) and amplitude x(1 +- 0.1).
SeedVariation tuningVariation();

struct TuneSpec {
  SearchSpec search{};
  int training_seeds = 3;
  int held_out_seeds = 10;
  double tune_duration = 1.0;      // s per training trial (20 cycles of the 0.05 s manoeuvre)
  double eval_duration = 5.0;      // s per held-out trial (the paper's 5 s)
  double ablation_duration = 2.0;  // s per held-out trial of the period ablation (20 and 10 cycles)
  double fig6_duration = 1.0;      // s per held-out trial of Fig. 6's gain sweep
  std::vector<double> ablation_periods = {0.1, 0.2};  // s, besides the main period
  std::vector<double> fig6_alphas = {5, 20, 50, 100, 200, 500, 1000, 2000};  // 1/s (APF and RMP kp = 2 alpha)
  SeedVariation variation = tuningVariation();  // what a seed varies, in every training and held-out run
  TrialSettings trial{};  // base: parameters (config file, command line), manoeuvre, periods
};
void validateTuneSpec(const TuneSpec& spec);

// One held-out evaluation: a variant's chosen setting under one torque-limit mode at one manoeuvre period.
struct HeldOutRow {
  std::string variant;
  std::string purpose;   // "main", "torque limits none", "period ablation", "fig6", "rmp ablation"
  collision::CollisionMethod method = collision::CollisionMethod::kNone;
  MethodParams params{};
  double period = 0.05;
  double alpha = std::numeric_limits<double>::quiet_NaN();  // fig6: the gain on the axis
  std::string change;    // rmp ablation: which parameters were set back to their untuned values
  std::vector<TrialResult> runs;  // one per held-out seed
};

struct VariantChoice {
  std::string variant;
  int selected = -1;            // index into TuneReport::candidates
  std::string rule;
  std::vector<int> candidates;  // all of this variant's candidates
  std::vector<int> front;       // indices into candidates (TuneReport::candidates) on the Pareto front
};

struct TuneReport {
  TuneSpec spec;
  std::vector<Candidate> candidates;
  std::vector<CandidateScore> scores;       // per candidate, on the training seeds
  std::vector<TrialResult> training_runs;   // every candidate x training seed (records dropped)
  std::vector<int> training_candidate;      // the candidate of each training run
  std::vector<VariantChoice> choices;
  std::vector<HeldOutRow> held_out;
  std::vector<std::uint64_t> training_seeds, held_out_seeds;
  double tuning_wall_seconds = 0.0, held_out_wall_seconds = 0.0;
  int threads = 1;
};

// Runs the training trials of `candidates` (each on every training seed) and returns their results in order
// candidate-major. Refuses seeds outside the training range.
std::vector<TrialResult> runTraining(const std::vector<Candidate>& candidates, const std::vector<std::uint64_t>& seeds,
                                     const TuneSpec& spec, int threads, const SweepProgress& progress = {});

// Everything above. `progress` gets (phase, done, total).
using TuneProgress = std::function<void(const std::string& phase, std::size_t done, std::size_t total)>;
TuneReport runCollisionTuning(const TuneSpec& spec, int threads, const TuneProgress& progress = {});

// The variants in the order they are reported.
const std::vector<std::string>& tunedVariants();

}  // namespace rmpwbc::sim::mc
