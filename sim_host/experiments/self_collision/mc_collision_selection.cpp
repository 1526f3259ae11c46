#include "sim_host/experiments/self_collision/mc_collision_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rmpwbc::sim::mc {

CandidateScore scoreCandidate(int index, const std::vector<TrialResult>& results, const std::vector<int>& candidate_of) {
  CandidateScore s;
  s.candidate = index;
  double time_sum = 0.0, error_sum = 0.0, instances_sum = 0.0;
  for (std::size_t k = 0; k < results.size() && k < candidate_of.size(); ++k) {
    if (candidate_of[k] != index) continue;
    const TrialResult& r = results[k];
    ++s.seeds;
    time_sum += r.time_in_collision;
    error_sum += r.mean_tracking_error;
    instances_sum += static_cast<double>(r.collision_instances);
    s.collision_time_max = std::max(s.collision_time_max, r.time_in_collision);
    s.tracking_error_max = std::max(s.tracking_error_max, r.max_tracking_error);
    s.max_penetration = std::max(s.max_penetration, r.max_penetration);
  }
  if (s.seeds > 0) {
    s.collision_time_mean = time_sum / s.seeds;
    s.tracking_error_mean = error_sum / s.seeds;
    s.instances_mean = instances_sum / s.seeds;
  }
  s.collision_free = s.seeds > 0 && s.collision_time_max == 0.0;
  return s;
}

std::vector<int> paretoFront(const std::vector<CandidateScore>& scores) {
  std::vector<int> order(scores.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // By tracking error, then collision time, then list order: a sweep keeps every point that lowers the best
  // collision time seen so far.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const CandidateScore& x = scores[static_cast<std::size_t>(a)];
    const CandidateScore& y = scores[static_cast<std::size_t>(b)];
    if (x.tracking_error_mean != y.tracking_error_mean) return x.tracking_error_mean < y.tracking_error_mean;
    return x.collision_time_mean < y.collision_time_mean;
  });
  std::vector<int> front;
  double best_time = std::numeric_limits<double>::infinity();
  for (int i : order) {
    const double t = scores[static_cast<std::size_t>(i)].collision_time_mean;
    if (t < best_time) {
      front.push_back(i);
      best_time = t;
    }
  }
  return front;
}

int selectCandidate(const std::vector<CandidateScore>& scores, std::string* rule) {
  int best = -1;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!scores[i].collision_free) continue;
    if (best < 0 || scores[i].tracking_error_mean < scores[static_cast<std::size_t>(best)].tracking_error_mean)
      best = static_cast<int>(i);
  }
  if (best >= 0) {
    if (rule) *rule = "collision-free on every training seed, lowest tracking error";
    return best;
  }
  const std::vector<int> front = paretoFront(scores);
  if (front.empty()) return -1;
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo, e_lo = t_lo, e_hi = -t_lo;
  for (int i : front) {
    const CandidateScore& s = scores[static_cast<std::size_t>(i)];
    t_lo = std::min(t_lo, s.collision_time_mean);
    t_hi = std::max(t_hi, s.collision_time_mean);
    e_lo = std::min(e_lo, s.tracking_error_mean);
    e_hi = std::max(e_hi, s.tracking_error_mean);
  }
  const auto scaled = [](double v, double lo, double hi) { return hi > lo ? (v - lo) / (hi - lo) : 0.0; };
  double best_d = std::numeric_limits<double>::infinity();
  for (int i : front) {
    const CandidateScore& s = scores[static_cast<std::size_t>(i)];
    const double d = std::hypot(scaled(s.collision_time_mean, t_lo, t_hi), scaled(s.tracking_error_mean, e_lo, e_hi));
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  if (rule) *rule = "Pareto knee (no candidate collision-free on every training seed)";
  return best;
}

}  // namespace rmpwbc::sim::mc
