#include "sim_host/experiments/push_recovery/push_sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "firmware/config/strict_number.hpp"
#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/gait/gait_scheduler.hpp"
#include "sim_host/simulation/simulation.hpp"

namespace rmpwbc::sim {
namespace {

constexpr std::size_t kMaxRangeValues = 10000;
constexpr double kMaxPushForce = 1e4;  // N; beyond this it is not a push (as pat-sim push)

std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  for (;;) {
    const std::string::size_type end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return parts;
    begin = end + 1;
  }
}

double parseFiniteNumber(const std::string& flag, const std::string& whole, const std::string& text) {
  std::string why;
  const std::optional<double> v = config::parseStrictDouble(text, why);  // decimal only: no hex, no inf
  if (!v) throw std::invalid_argument(flag + ": '" + text + "' in '" + whole + "' is not a finite number");
  return *v;
}

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<PushStrategy> strategyFromName(const std::string& name) {
  for (PushStrategy s : {PushStrategy::kBaseline, PushStrategy::kProposed, PushStrategy::kNoAvoidance}) {
    if (name == toString(s)) return s;
  }
  return std::nullopt;
}

template <typename T>
bool hasDuplicates(std::vector<T> values) {
  std::sort(values.begin(), values.end());
  return std::adjacent_find(values.begin(), values.end()) != values.end();
}

// The first control tick at or after `time`, and never tick 0: the scenario gives its command from the callback
// that follows a tick, and the controller takes it on the next one (whose time is ticks * control_period).
double firstTickAtOrAfter(double time, double control_period) {
  auto tick = static_cast<std::int64_t>(std::max(1.0, std::ceil(time / control_period)));
  while (tick > 1 && static_cast<double>(tick - 1) * control_period >= time) --tick;
  while (static_cast<double>(tick) * control_period < time) ++tick;
  return static_cast<double>(tick) * control_period;
}

const char* footName(gait::Foot foot) { return foot == gait::Foot::kLeft ? "left" : "right"; }

std::size_t strategyIndex(const PushSweep& sweep, PushStrategy strategy) {
  const auto it = std::find(sweep.strategies.begin(), sweep.strategies.end(), strategy);
  return static_cast<std::size_t>(it - sweep.strategies.begin());  // == size() when absent
}

// Counts of one group and its paired ratios. A push is identified by its position in the plan divided by the
// number of strategies: planPushSweep puts the strategies' runs of one push next to each other.
PushSweepGroupSummary summarizeGroup(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results,
                                     const std::string& label, const std::optional<PushInstant>& instant) {
  const PushSweep& sweep = plan.sweep;
  PushSweepGroupSummary g;
  g.label = label;
  g.strategies.resize(sweep.strategies.size());
  const std::size_t baseline = strategyIndex(sweep, PushStrategy::kBaseline);
  const std::size_t proposed = strategyIndex(sweep, PushStrategy::kProposed);
  g.paired = baseline < sweep.strategies.size() && proposed < sweep.strategies.size();
  const std::size_t per_push = sweep.strategies.size();
  for (std::size_t first = 0; first + per_push <= results.size(); first += per_push) {
    for (std::size_t s = 0; s < per_push; ++s) {
      if (results[first + s].trial.strategy != sweep.strategies[s]) {
        throw std::invalid_argument("summarizePushSweep: results are not in plan order");
      }
    }
    if (instant && results[first].trial.instant != *instant) continue;
    for (std::size_t s = 0; s < per_push; ++s) {
      ++g.strategies[s].trials;
      g.strategies[s].successes += results[first + s].success ? 1 : 0;
    }
    if (g.paired && results[first + baseline].success && results[first + proposed].success) ++g.both_succeed;
  }
  if (g.paired) {
    const StrategyTally& b = g.strategies[baseline];
    const StrategyTally& p = g.strategies[proposed];
    if (b.successes > 0) {
      g.eta_p_given_b = static_cast<double>(g.both_succeed) / b.successes;
      g.improvement = p.rate() / b.rate() - 1.0;
    }
    if (p.successes > 0) g.eta_b_given_p = static_cast<double>(g.both_succeed) / p.successes;
  }
  return g;
}

}  // namespace

const char* toString(PushInstant instant) {
  switch (instant) {
    case PushInstant::kT1: return "T1";
    case PushInstant::kT2: return "T2";
    case PushInstant::kT3: return "T3";
    case PushInstant::kT4: return "T4";
  }
  return "unknown";
}

std::vector<double> rangeValues(const ValueRange& r) {
  if (!std::isfinite(r.first) || !std::isfinite(r.last) || !std::isfinite(r.step)) {
    throw std::invalid_argument("range bounds and step must be finite");
  }
  if (!(r.step > 0.0)) throw std::invalid_argument("range step must be > 0");
  if (r.first > r.last) throw std::invalid_argument("range start must not exceed its end");
  // The tolerance lets 0:0.3:0.1 end at 0.3 although 3 * 0.1 rounds above it.
  const double span = (r.last - r.first) / r.step;
  if (!(span < static_cast<double>(kMaxRangeValues))) {
    throw std::invalid_argument("range has more than " + std::to_string(kMaxRangeValues) + " values");
  }
  const auto count = static_cast<std::size_t>(std::floor(span + 1e-9)) + 1;
  std::vector<double> values(count);
  // Multiplied, not accumulated, so the values do not drift.
  for (std::size_t i = 0; i < count; ++i) values[i] = r.first + static_cast<double>(i) * r.step;
  return values;
}

std::size_t pushSweepTrialCount(const PushSweep& s) {
  // Saturating, so absurd sizes are reported as too many rather than wrapping around.
  double n = static_cast<double>(s.forces.size()) * static_cast<double>(s.directions_deg.size()) *
             static_cast<double>(s.instants.size()) * static_cast<double>(s.strategies.size()) *
             static_cast<double>(std::max(0, s.seeds));
  n = std::min(n, 1e18);
  return static_cast<std::size_t>(n);
}

void validatePushSweep(const PushSweep& s) {
  auto bad = [](const std::string& message) { throw std::invalid_argument(message); };
  if (s.forces.empty()) bad("no push forces given");
  for (double f : s.forces) {
    if (!std::isfinite(f) || f < 0.0 || f > kMaxPushForce) {
      char text[64];
      std::snprintf(text, sizeof text, "push forces must lie in [0, 10000] N, got %g", f);
      bad(text);
    }
  }
  if (s.directions_deg.empty()) bad("no push directions given");
  for (double d : s.directions_deg) {
    if (!std::isfinite(d)) bad("push directions must be finite");
  }
  if (s.instants.empty()) bad("no push instants given");
  if (hasDuplicates(s.instants)) bad("a push instant is listed twice");
  if (s.strategies.empty()) bad("no strategies given");
  if (hasDuplicates(s.strategies)) bad("a strategy is listed twice");
  if (s.seeds < 1) bad("seeds must be >= 1");
  if (s.first_seed < 1 || s.first_seed > 1000000000) bad("first seed must lie in [1, 1e9]");
  if (!(s.push_duration > 0.0) || s.push_duration > 1.0) bad("push duration must lie in (0, 1] s");
  if (!(s.evaluation_window > 0.0) || s.evaluation_window > 60.0) bad("evaluation window must lie in (0, 60] s");
  if (!(s.cycle_after >= 0.0) || s.cycle_after > 600.0) bad("cycle_after must lie in [0, 600] s");
  if (!std::isfinite(s.walk_vx) || std::abs(s.walk_vx) > 10.0) bad("walk velocity must lie in [-10, 10] m/s");
  if (pushSweepTrialCount(s) > kMaxPushSweepTrials) {
    bad("the sweep has " + std::to_string(pushSweepTrialCount(s)) + " trials, more than " +
        std::to_string(kMaxPushSweepTrials));
  }
}

std::array<double, kNumPushInstants> pushInstantTimes(const gait::GaitParameters& p, double step_command_time,
                                                      double control_period, double earliest) {
  if (const gait::ConfigError e = gait::GaitScheduler::validate(p); e != gait::ConfigError::kNone) {
    throw std::invalid_argument(std::string("gait parameters: ") + gait::toString(e));
  }
  if (!(control_period > 0.0) || !std::isfinite(step_command_time) || !std::isfinite(earliest)) {
    throw std::invalid_argument("push instants need a positive control period and finite times");
  }
  const double command_tick = firstTickAtOrAfter(step_command_time, control_period);
  // The first cycle starts after the weight shift that follows the step command.
  const double gait_start = command_tick + p.weight_shift_duration;
  // At least one whole cycle after the start: the first double stance follows standing, not a step.
  const double cycles = std::max(1.0, std::ceil((earliest - gait_start) / p.period - 1e-9));
  const double cycle = gait_start + cycles * p.period;
  // A cycle is dual support, unload, swing, load of the first foot, then the same for the second foot.
  const double swing_begin = p.dual_support_duration + p.unload_duration;
  const double swing_middle = swing_begin + 0.5 * p.swingDuration();
  // Both feet are down from the start of the previous foot's load (offset -load) to the end of the unload.
  const double double_stance_middle = 0.5 * (swing_begin - p.load_duration);
  const double half = 0.5 * p.period;
  const std::array<double, kNumPushInstants> times = {cycle + double_stance_middle, cycle + swing_middle,
                                                      cycle + half + double_stance_middle, cycle + half + swing_middle};

  // The gait scheduler is the authority on the phases: if its layout ever changes, fail loudly rather than push
  // in the wrong phase.
  gait::GaitScheduler scheduler;
  scheduler.setParameters(p);
  scheduler.update(command_tick, gait::GaitCommand{gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
  const gait::Foot first = p.first_swing_foot;
  for (int i = 0; i < kNumPushInstants; ++i) {
    const gait::GaitState s = scheduler.predict(times[static_cast<std::size_t>(i)]);
    const bool swing_instant = i % 2 == 1;
    const gait::Foot swing_foot = i < 2 ? first : gait::otherFoot(first);
    const bool ok = swing_instant ? s.phase == gait::PhaseKind::kSwing && s.phase_foot == swing_foot &&
                                        std::abs(s.phase_progress - 0.5) < 1e-6
                                  : s.stepping && s.feet[0].in_contact && s.feet[1].in_contact;
    if (!ok) {
      throw std::logic_error(std::string("push instant ") + toString(static_cast<PushInstant>(i)) + " at " +
                             std::to_string(times[static_cast<std::size_t>(i)]) +
                             " s disagrees with the gait scheduler (phase " + gait::toString(s.phase) + ")");
    }
  }
  return times;
}

double defaultPushStart(const std::string& config_path) {
  const control::LocomotionConfig config =
      control::loadLocomotionConfig(config_path.empty() ? std::string(RMPWBC_DEFAULT_CONFIG) : config_path);
  return pushInstantTimes(config.gait, LocomotionScenarioOptions{}.step_start, SimulationSettings{}.control_period,
                          PushSweep{}.cycle_after)[static_cast<std::size_t>(PushInstant::kT2)];
}

std::string describePushInstant(PushInstant instant, const gait::GaitParameters& gait) {
  const gait::Foot first = gait.first_swing_foot;
  switch (instant) {
    case PushInstant::kT1: return std::string("double stance, ") + footName(first) + " swing next";
    case PushInstant::kT2: return std::string(footName(first)) + " swing";
    case PushInstant::kT3: return std::string("double stance, ") + footName(gait::otherFoot(first)) + " swing next";
    case PushInstant::kT4: return std::string(footName(gait::otherFoot(first))) + " swing";
  }
  return "unknown";
}

PushSweepPlan planPushSweep(const PushSweep& sweep) {
  validatePushSweep(sweep);
  PushSweepPlan plan;
  plan.sweep = sweep;
  plan.config_path = sweep.config_path.empty() ? std::string(RMPWBC_DEFAULT_CONFIG) : sweep.config_path;
  // The same checks as every configuration read (regular, bounded, non-empty, complete), keeping the text.
  config::ConfigFile parsed = config::ConfigFile::load(plan.config_path, &plan.config_text);
  if (!sweep.overrides.empty()) {
    plan.config_text = config::applyValueOverrides(plan.config_text, sweep.overrides, plan.config_path);
    parsed = config::ConfigFile::parse(plan.config_text, plan.config_path + " (with --set)");
  }
  control::readLocomotionConfig(parsed, plan.config);
  parsed.requireAllConsumed();
  parsed.requireAllPresent();
  plan.gait = plan.config.gait;
  plan.instant_times = pushInstantTimes(plan.gait, LocomotionScenarioOptions{}.step_start,
                                        SimulationSettings{}.control_period, sweep.cycle_after);
  plan.trials.reserve(pushSweepTrialCount(sweep));
  for (PushInstant instant : sweep.instants) {
    for (double force : sweep.forces) {
      for (double direction : sweep.directions_deg) {
        for (std::uint64_t seed = sweep.first_seed; seed < sweep.first_seed + static_cast<std::uint64_t>(sweep.seeds);
             ++seed) {
          for (PushStrategy strategy : sweep.strategies) {
            PushTrial t;
            t.strategy = strategy;
            t.force = force;
            t.direction_deg = direction;
            t.instant = instant;
            t.push_time = plan.instant_times[static_cast<std::size_t>(instant)];
            t.seed = static_cast<std::uint64_t>(seed);
            plan.trials.push_back(t);
          }
        }
      }
    }
  }
  return plan;
}

bool sameOutcome(const PushTrialResult& a, const PushTrialResult& b) {
  const PushTrial& x = a.trial;
  const PushTrial& y = b.trial;
  return x.strategy == y.strategy && x.force == y.force && x.direction_deg == y.direction_deg &&
         x.instant == y.instant && x.push_time == y.push_time && x.seed == y.seed && a.success == b.success &&
         a.fallen == b.fallen && a.fall_time == b.fall_time && a.safety_stop == b.safety_stop &&
         a.collisions == b.collisions && a.crossing_steps == b.crossing_steps &&
         a.max_penetration == b.max_penetration;
}

LocomotionScenarioOptions pushTrialOptions(const PushSweepPlan& plan, const PushTrial& trial) {
  LocomotionScenarioOptions o;
  o.scenario = "push";
  o.duration = trial.push_time + plan.sweep.evaluation_window;
  o.seed = trial.seed;
  o.config_path = plan.config_path;
  o.config = plan.config;
  o.true_state = plan.sweep.true_state;
  o.push_force = trial.force;
  o.push_direction_deg = trial.direction_deg;
  o.push_start = trial.push_time;
  o.push_duration = plan.sweep.push_duration;
  o.strategy = trial.strategy;
  // Walking pushes: one command from the start (given with the step command); none when stepping in place, so
  // that those trials are exactly the ones without the option.
  if (plan.sweep.walk_vx != 0.0) o.walk_profile = {WalkSetpoint{0.0, plan.sweep.walk_vx, 0.0, 0.0}};
  o.record_table = false;  // a trial's result is its summary row
  o.time_after_fall = 0.0;  // the fall decides the trial
  return o;
}

PushTrialResult pushTrialResult(const PushTrial& trial, const LocomotionScenarioResult& r) {
  PushTrialResult out;
  out.trial = trial;
  out.success = r.success();
  out.fallen = r.fallen;
  out.fall_time = r.fallen ? r.fall_time : -1.0;
  out.safety_stop = r.safety_stop;
  out.collisions = r.self_collisions;
  out.crossing_steps = r.crossing_steps;
  out.max_penetration = r.max_penetration;
  out.wall_time = r.wall_time;
  return out;
}

PushTrialResult runPushTrial(const PushSweepPlan& plan, const PushTrial& trial) {
  return pushTrialResult(trial, runLocomotionScenario(pushTrialOptions(plan, trial)));
}

std::vector<PushTrialResult> runPushSweep(const PushSweepPlan& plan, int threads, const PushSweepProgress& progress) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const std::size_t total = plan.trials.size();
  std::vector<PushTrialResult> results(total);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards done, first_error and the progress callback
  std::size_t done = 0;
  std::exception_ptr first_error;
  auto worker = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total) return;
      try {
        // Each trial writes only its own slot: the order of completion cannot change the results.
        results[i] = runPushTrial(plan, plan.trials[i]);
        const std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (progress) progress(done, total);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        stop.store(true);
        return;
      }
    }
  };
  const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(1, total));
  std::vector<std::thread> pool;
  try {
    for (std::size_t t = 0; t < count; ++t) pool.emplace_back(worker);
  } catch (...) {
    // Could not start a thread: let the ones running finish their current trial, then report.
    stop.store(true);
    for (std::thread& t : pool) t.join();
    throw;
  }
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return results;
}

PushSweepSummary summarizePushSweep(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results) {
  if (results.size() != plan.trials.size()) {
    throw std::invalid_argument("summarizePushSweep: " + std::to_string(results.size()) + " results for " +
                                std::to_string(plan.trials.size()) + " trials");
  }
  const PushSweep& sweep = plan.sweep;
  PushSweepSummary summary;
  for (PushInstant instant : sweep.instants) {
    summary.per_instant.push_back(summarizeGroup(plan, results, toString(instant), instant));
  }
  summary.all = summarizeGroup(plan, results, "all", std::nullopt);

  const std::size_t ns = sweep.strategies.size(), nf = sweep.forces.size(), ni = sweep.instants.size();
  std::vector<std::vector<std::vector<StrategyTally>>> by_force(
      ni, std::vector<std::vector<StrategyTally>>(ns, std::vector<StrategyTally>(nf)));
  std::vector<std::vector<StrategyTally>> by_force_all(ns, std::vector<StrategyTally>(nf));
  for (const PushTrialResult& r : results) {
    const auto i = static_cast<std::size_t>(
        std::find(sweep.instants.begin(), sweep.instants.end(), r.trial.instant) - sweep.instants.begin());
    const std::size_t s = strategyIndex(sweep, r.trial.strategy);
    const auto f = static_cast<std::size_t>(
        std::find(sweep.forces.begin(), sweep.forces.end(), r.trial.force) - sweep.forces.begin());
    if (i >= ni || s >= ns || f >= nf) throw std::invalid_argument("summarizePushSweep: a result is not in the plan");
    for (StrategyTally* t : {&by_force[i][s][f], &by_force_all[s][f]}) {
      ++t->trials;
      t->successes += r.success ? 1 : 0;
    }
  }
  summary.rate_by_force.assign(ni, std::vector<std::vector<double>>(ns, std::vector<double>(nf)));
  summary.rate_by_force_all.assign(ns, std::vector<double>(nf));
  for (std::size_t s = 0; s < ns; ++s) {
    for (std::size_t f = 0; f < nf; ++f) {
      for (std::size_t i = 0; i < ni; ++i) summary.rate_by_force[i][s][f] = by_force[i][s][f].rate();
      summary.rate_by_force_all[s][f] = by_force_all[s][f].rate();
    }
  }
  return summary;
}

std::vector<double> parseValueRange(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = splitList(text, ':');
  if (parts.size() != 1 && parts.size() != 3) {
    throw std::invalid_argument(flag + ": expected a:b:step or a single value, got '" + text + "'");
  }
  ValueRange r;
  r.first = parseFiniteNumber(flag, text, parts[0]);
  r.last = parts.size() == 3 ? parseFiniteNumber(flag, text, parts[1]) : r.first;
  r.step = parts.size() == 3 ? parseFiniteNumber(flag, text, parts[2]) : 1.0;
  try {
    return rangeValues(r);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag + ": " + e.what() + " in '" + text + "'");
  }
}

std::vector<PushInstant> parsePushInstants(const std::string& flag, const std::string& text) {
  std::vector<PushInstant> instants;
  for (const std::string& part : splitList(text, ',')) {
    const std::string name = lowercase(part);
    std::optional<PushInstant> found;
    for (int i = 0; i < kNumPushInstants; ++i) {
      if (name == lowercase(toString(static_cast<PushInstant>(i)))) found = static_cast<PushInstant>(i);
    }
    if (!found) throw std::invalid_argument(flag + ": unknown instant '" + part + "' (T1, T2, T3, T4)");
    if (std::find(instants.begin(), instants.end(), *found) != instants.end()) {
      throw std::invalid_argument(flag + ": instant '" + part + "' listed twice");
    }
    instants.push_back(*found);
  }
  return instants;
}

std::vector<PushStrategy> parsePushStrategies(const std::string& flag, const std::string& text) {
  std::vector<PushStrategy> strategies;
  for (const std::string& part : splitList(text, ',')) {
    const std::optional<PushStrategy> found = strategyFromName(part);
    if (!found) {
      throw std::invalid_argument(flag + ": unknown strategy '" + part + "' (baseline, proposed, no-avoidance)");
    }
    if (std::find(strategies.begin(), strategies.end(), *found) != strategies.end()) {
      throw std::invalid_argument(flag + ": strategy '" + part + "' listed twice");
    }
    strategies.push_back(*found);
  }
  return strategies;
}

int parseCount(const std::string& flag, const std::string& text, int max) {
  std::string why;
  const std::optional<long long> v = config::parseStrictInteger<long long>(text, why);
  if (!v || *v < 1 || *v > max) {
    throw std::invalid_argument(flag + " needs an integer in [1, " + std::to_string(max) + "], got '" + text + "'");
  }
  return static_cast<int>(*v);
}

}  // namespace rmpwbc::sim
