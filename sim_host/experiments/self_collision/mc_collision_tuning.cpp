#include "sim_host/experiments/self_collision/mc_collision_tuning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rmpwbc::sim::mc {
namespace {

using collision::CollisionMethod;
using collision::TorqueLimitMode;

const std::vector<std::string> kVariants = {"none", "apf", "cbf", "cbf-slack", "rmp", "rmp-fixed-metric"};

TrialSettings trialFor(const TuneSpec& spec, CollisionMethod method, const MethodParams& params, std::uint64_t seed,
                       double duration) {
  TrialSettings t = spec.trial;
  t.method = method;
  t.params = params;
  t.alpha = std::numeric_limits<double>::quiet_NaN();
  t.seed = seed;
  t.duration = duration;
  t.variation = spec.variation;
  t.record = false;
  t.record_states = false;
  return t;
}

// Drops what the tuning does not keep (records) as soon as a run is done, so thousands of runs stay small.
void dropRecords(TrialResult& r) {
  r.record = TrialRecord{};
  r.collision_points.clear();
  r.collision_points.shrink_to_fit();
}

double elapsed(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SeedVariation tuningVariation() {
  SeedVariation v;
  v.joint_angle = 0.02;
  v.joint_rate = 0.5;
  v.sensor_angle_noise = 2e-4;
  v.sensor_rate_noise = 0.05;
  v.phase = 0.3;
  v.amplitude = 0.1;
  return v;
}

const std::vector<std::string>& tunedVariants() { return kVariants; }

void validateTuneSpec(const TuneSpec& spec) {
  validateSearchSpec(spec.search);
  const SeedSplit split(spec.training_seeds, spec.held_out_seeds);  // throws on bad counts
  if (spec.held_out_seeds < 10) throw std::invalid_argument("held-out seeds: at least 10");
  for (double d : {spec.tune_duration, spec.eval_duration, spec.ablation_duration, spec.fig6_duration})
    if (!(d > 0.0) || d > 600.0) throw std::invalid_argument("durations: each in (0, 600] s");
  for (double p : spec.ablation_periods)
    if (!(p > 0.0) || p > 10.0) throw std::invalid_argument("ablation periods: each in (0, 10] s");
  for (double a : spec.fig6_alphas)
    if (!(a > 0.0) || !std::isfinite(a)) throw std::invalid_argument("fig6 alphas: each > 0");
  validateMethodParams(spec.trial.params);
}

std::vector<TrialResult> runTraining(const std::vector<Candidate>& candidates, const std::vector<std::uint64_t>& seeds,
                                     const TuneSpec& spec, int threads, const SweepProgress& progress) {
  for (std::uint64_t s : seeds) SeedSplit::requireTraining(s);
  std::vector<TrialSettings> trials;
  for (const Candidate& c : candidates)
    for (std::uint64_t s : seeds) trials.push_back(trialFor(spec, c.method, c.params, s, spec.tune_duration));
  return runTrials(trials, threads, progress, dropRecords);
}

TuneReport runCollisionTuning(const TuneSpec& spec, int threads, const TuneProgress& progress) {
  validateTuneSpec(spec);
  TuneReport rep;
  rep.spec = spec;
  rep.threads = threads;
  const SeedSplit split(spec.training_seeds, spec.held_out_seeds);
  rep.training_seeds = split.trainingSeeds();
  rep.held_out_seeds = split.heldOutSeeds();
  // The tuning's torque limits: known to every method.
  MethodParams base = spec.trial.params;
  base.torque_limits = TorqueLimitMode::kAllMethods;
  const auto start = std::chrono::steady_clock::now();

  const auto train = [&](const std::vector<Candidate>& cands, const std::string& phase) {
    const int offset = static_cast<int>(rep.candidates.size());
    const std::vector<TrialResult> runs = runTraining(cands, rep.training_seeds, spec, threads,
                                                      [&](std::size_t d, std::size_t t) {
                                                        if (progress) progress(phase, d, t);
                                                      });
    for (std::size_t i = 0; i < runs.size(); ++i) {
      rep.training_runs.push_back(runs[i]);
      rep.training_candidate.push_back(offset + static_cast<int>(i / rep.training_seeds.size()));
    }
    for (const Candidate& c : cands) rep.candidates.push_back(c);
    for (std::size_t i = 0; i < cands.size(); ++i)
      rep.scores.push_back(scoreCandidate(offset + static_cast<int>(i), rep.training_runs, rep.training_candidate));
  };
  // The rule applied to every candidate of each variant so far.
  const auto choose = [&] {
    rep.choices.clear();
    for (const std::string& v : kVariants) {
      VariantChoice c;
      c.variant = v;
      std::vector<CandidateScore> scores;
      for (std::size_t i = 0; i < rep.candidates.size(); ++i) {
        if (rep.candidates[i].variant != v) continue;
        c.candidates.push_back(static_cast<int>(i));
        scores.push_back(rep.scores[i]);
      }
      if (scores.empty()) continue;
      const int k = selectCandidate(scores, &c.rule);
      c.selected = c.candidates[static_cast<std::size_t>(k)];
      for (int f : paretoFront(scores)) c.front.push_back(c.candidates[static_cast<std::size_t>(f)]);
      rep.choices.push_back(c);
    }
  };

  train(firstStageCandidates(spec.search, base), "tune stage 1");
  choose();
  std::vector<Candidate> best;
  for (const VariantChoice& c : rep.choices) best.push_back(rep.candidates[static_cast<std::size_t>(c.selected)]);
  train(secondStageCandidates(spec.search, best), "tune stage 2");
  choose();
  rep.tuning_wall_seconds = elapsed(start);

  // Held-out evaluation.
  const auto held_start = std::chrono::steady_clock::now();
  for (std::uint64_t s : rep.held_out_seeds) SeedSplit::requireHeldOut(s);
  const auto addRow = [&](const VariantChoice& c, const std::string& purpose, MethodParams p, double period,
                          double alpha) {
    HeldOutRow row;
    row.variant = c.variant;
    row.purpose = purpose;
    row.method = rep.candidates[static_cast<std::size_t>(c.selected)].method;
    row.params = p;
    row.period = period;
    row.alpha = alpha;
    rep.held_out.push_back(row);
  };
  for (const VariantChoice& c : rep.choices) {
    const MethodParams chosen = rep.candidates[static_cast<std::size_t>(c.selected)].params;
    addRow(c, "main", chosen, spec.trial.manoeuvre.period, std::numeric_limits<double>::quiet_NaN());
    MethodParams unaware = chosen;
    unaware.torque_limits = TorqueLimitMode::kNone;
    addRow(c, "torque limits none", unaware, spec.trial.manoeuvre.period, std::numeric_limits<double>::quiet_NaN());
    for (double period : spec.ablation_periods)
      addRow(c, "period ablation", chosen, period, std::numeric_limits<double>::quiet_NaN());
    if (c.variant == "none" || c.variant == "rmp-fixed-metric") continue;
    for (double a : spec.fig6_alphas) {
      MethodParams p = chosen;
      if (c.variant == "apf") p.apf.kp = 2.0 * a;
      else if (c.variant == "rmp") p.rmp.kp = 2.0 * a;
      else p.cbf_alpha = a;
      addRow(c, "fig6", p, spec.trial.manoeuvre.period, a);
    }
  }
  for (const VariantChoice& c : rep.choices) {
    if (c.variant != "rmp") continue;
    const MethodParams chosen = rep.candidates[static_cast<std::size_t>(c.selected)].params;
    const rmp::CollisionRmpParams untuned = MethodParams::defaultRmp();
    const std::vector<std::pair<std::string, std::vector<std::pair<const char*, double>>>> changes = {
        {"kd", {{"rmp.kd", untuned.kd}}},
        {"eps_d", {{"rmp.eps_d", untuned.eps_d}}},
        {"kd, eps_d (damping untuned)", {{"rmp.kd", untuned.kd}, {"rmp.eps_d", untuned.eps_d}}},
        {"mu", {{"rmp.mu", untuned.mu}}},
        {"eps_m", {{"rmp.eps_m", untuned.eps_m}}},
        {"lm", {{"rmp.lm", untuned.lm}}},
        {"mu, eps_m, lm (metric untuned)", {{"rmp.mu", untuned.mu}, {"rmp.eps_m", untuned.eps_m}, {"rmp.lm", untuned.lm}}},
        {"vd", {{"rmp.vd", untuned.vd}}},
        {"r", {{"rmp.r", untuned.r}}},
        {"lp", {{"rmp.lp", untuned.lp}}},
        {"kp", {{"rmp.kp", untuned.kp}}},
    };
    for (const auto& [label, keys] : changes) {
      MethodParams p = chosen;
      for (const auto& [key, value] : keys) {
        char text[32];
        std::snprintf(text, sizeof text, "%.17g", value);
        setMethodParam(p, key, text, "rmp ablation");
      }
      addRow(c, "rmp ablation", p, spec.trial.manoeuvre.period, std::numeric_limits<double>::quiet_NaN());
      rep.held_out.back().change = label;
    }
  }
  std::vector<TrialSettings> trials;
  for (const HeldOutRow& row : rep.held_out) {
    const double duration = row.purpose == "fig6" ? spec.fig6_duration
                            : (row.purpose == "period ablation" || row.purpose == "rmp ablation")
                                ? spec.ablation_duration
                                : spec.eval_duration;
    for (std::uint64_t s : rep.held_out_seeds) {
      TrialSettings t = trialFor(spec, row.method, row.params, s, duration);
      t.manoeuvre.period = row.period;
      trials.push_back(t);
    }
  }
  const std::vector<TrialResult> runs = runTrials(
      trials, threads, [&](std::size_t d, std::size_t t) { if (progress) progress("held-out", d, t); }, dropRecords);
  const std::size_t n = rep.held_out_seeds.size();
  for (std::size_t i = 0; i < rep.held_out.size(); ++i)
    rep.held_out[i].runs.assign(runs.begin() + static_cast<std::ptrdiff_t>(i * n),
                                runs.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
  rep.held_out_wall_seconds = elapsed(held_start);
  return rep;
}

}  // namespace rmpwbc::sim::mc
