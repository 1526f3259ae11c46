// Scoring a candidate over the training seeds, the Pareto front of collision time against tracking error, and
// the selection rule of the tuning:
//
//   among the candidates with zero time in collision on every training seed, the one with the lowest mean
//   tracking error (mean over the seeds of each run's mean over ticks and feet); if no candidate of the method is
//   collision-free on every seed, the knee of its Pareto front: with both objectives scaled to [0, 1] over the
//   front, the point closest to the origin.
//
// Ties (equal error) go to the candidate listed first, so the choice is a function of the candidates' order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"
#include "sim_host/experiments/self_collision/mc_collision_search.hpp"

namespace rmpwbc::sim::mc {

struct CandidateScore {
  int candidate = -1;                  // index into the candidate list
  int seeds = 0;
  double collision_time_mean = 0.0;    // s, over seeds
  double collision_time_max = 0.0;     // s
  double tracking_error_mean = 0.0;    // m, mean over seeds of the runs' mean tracking error
  double tracking_error_max = 0.0;     // m, the largest per-foot max over seeds
  double max_penetration = 0.0;        // m, over seeds
  double instances_mean = 0.0;
  bool collision_free = false;         // zero time in collision on every seed
};

// Scores candidate `index` from its runs (all results whose `candidate_of[k] == index`).
CandidateScore scoreCandidate(int index, const std::vector<TrialResult>& results, const std::vector<int>& candidate_of);

// Indices (into `scores`) of the non-dominated points in (collision_time_mean, tracking_error_mean), both
// minimised, sorted by increasing tracking error. A point equal to another in both is kept once (the first).
std::vector<int> paretoFront(const std::vector<CandidateScore>& scores);

// Index into `scores` of the selected candidate (the rule above); `rule` says which branch chose it
// ("collision-free, lowest tracking error" or "Pareto knee (no collision-free candidate)"). -1 if empty.
int selectCandidate(const std::vector<CandidateScore>& scores, std::string* rule = nullptr);

}  // namespace rmpwbc::sim::mc
