// The paper's push-recovery experiment (section "Push recovery", Table I, Fig. 4(c)) as a sweep of independent
// closed-loop trials: pushes of several forces and directions in the transverse plane, for 20 ms, at four instants
// of one gait cycle (T1, T3: double stance; T2, T4: swings), under each strategy; a trial fails when the base
// drops below 0.25 m, the legs collide or the safety supervisor stops the robot within the evaluation window
// (3 s) after the push. Each trial is one runLocomotionScenario() push run.
//
// Determinism: a trial depends only on its own parameters. Its simulation seed is its seed index (1..seeds), the
// same seed `pat-sim push --seed` takes, so any row of the sweep can be re-run on its own; and the same push under
// two strategies sees the same noise streams, which is what the paired ratios eta compare. Results therefore do
// not depend on the number of worker threads or on the order in which trials finish.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "firmware/config/config_overrides.hpp"
#include "firmware/control/locomotion_config.hpp"
#include "firmware/gait/gait_types.hpp"
#include "sim_host/scenarios/pat_locomotion_scenario.hpp"

namespace rmpwbc::sim {

// The paper's four push instants within one gait cycle. With the first swing foot right (pat.cfg):
//   T1 double stance before the right swing, T2 right swing, T3 double stance before the left swing, T4 left swing.
enum class PushInstant { kT1, kT2, kT3, kT4 };
inline constexpr int kNumPushInstants = 4;
const char* toString(PushInstant instant);  // "T1" ...

// Values a, a + step, ..., up to b (inclusive within a rounding tolerance).
struct ValueRange {
  double first = 0.0;
  double last = 0.0;
  double step = 1.0;
};
std::vector<double> rangeValues(const ValueRange& range);

struct PushSweep {
  std::vector<double> forces = rangeValues({10.0, 100.0, 10.0});           // N (paper: 10-100 N)
  std::vector<double> directions_deg = rangeValues({0.0, 315.0, 45.0});    // 0 = +x (forward), 90 = +y (left)
  std::vector<PushInstant> instants = {PushInstant::kT1, PushInstant::kT2, PushInstant::kT3, PushInstant::kT4};
  std::vector<PushStrategy> strategies = {PushStrategy::kBaseline, PushStrategy::kProposed};
  int seeds = 1;                   // trials per (force, direction, instant, strategy): seeds first_seed.. (seeds of them)
  // The first seed. Tuning runs on one range of seeds (training) and results are reported on another, never
  // tuned on (held out): a figure measured on the seeds a setting was chosen on is not a result.
  std::uint64_t first_seed = 1;
  double push_duration = 0.02;     // s (paper: 20 ms)
  double evaluation_window = 3.0;  // s after the push start (paper: 3 s); the trial's simulated time ends there
  double cycle_after = 2.0;        // s, the instants lie in the first gait cycle starting at or after this time
  std::string config_path;         // empty: the source tree's sim_host/config/pat.cfg
  // Values replacing the file's (pat-sim sweep --set key=value: tuning runs); the plan's configuration text, and
  // so sweep.cfg, has them.
  std::vector<config::ValueOverride> overrides;
  bool true_state = false;         // feed the controller the simulator's state instead of the estimate
  // Walking pushes (pat-sim sweep --walk-vx): the robot walks forward at this body-frame velocity (m/s, a
  // pat-sim walk --vx command given with the step command at the start, ramped by the controller's [walk] shaping
  // and clamped to its limits) through the lead-in, the push and the evaluation window. The instants are the same
  // phases of the same gait (the gait's timing does not change with the velocity). 0: stepping in place, exactly
  // the trials without the option.
  double walk_vx = 0.0;
};

// Throws std::invalid_argument naming the offending field (empty lists, duplicates, forces outside [0, 10 kN],
// non-finite values, seeds < 1, durations out of range, more than kMaxPushSweepTrials trials).
inline constexpr std::size_t kMaxPushSweepTrials = 1000000;
void validatePushSweep(const PushSweep& sweep);
[[nodiscard]] std::size_t pushSweepTrialCount(const PushSweep& sweep);

// The times of T1..T4 (indexed by PushInstant) in the first gait cycle that starts at or after `earliest` (and
// never the first cycle of stepping, whose double stance follows standing, not a step). Derived from the gait
// parameters and checked against the gait scheduler itself: T2 and T4 are the middles of the first and second
// swing; T1 and T3 the middles of the windows with both feet on the ground (load of the foot that just landed,
// dual support, unload of the foot about to swing). `step_command_time` is when the step-in-place command is
// given; as in the simulation loop, the controller starts the gait on the first control tick at or after it.
// Throws std::invalid_argument for invalid gait parameters.
std::array<double, kNumPushInstants> pushInstantTimes(const gait::GaitParameters& gait, double step_command_time,
                                                      double control_period, double earliest);

// The push instant `pat-sim push` uses when no --push-start is given: T2 (the middle of the first swing foot's
// swing) of the gait in the configuration file (empty: the default configuration), placed as the sweep places it.
// Throws what reading the configuration throws, or std::invalid_argument for invalid gait parameters.
double defaultPushStart(const std::string& config_path);

// "double stance, right swing next", "right swing", ... for the configured first swing foot.
std::string describePushInstant(PushInstant instant, const gait::GaitParameters& gait);

struct PushTrial {
  PushStrategy strategy = PushStrategy::kProposed;
  double force = 0.0;          // N
  double direction_deg = 0.0;
  PushInstant instant = PushInstant::kT1;
  double push_time = 0.0;      // s
  std::uint64_t seed = 1;
};

// A sweep resolved against its configuration: the push times and every trial, in result order (instant, force,
// direction, seed, strategy - strategy innermost, so the strategies' runs of one push are adjacent rows).
struct PushSweepPlan {
  PushSweep sweep;
  std::string config_path;               // the file read
  std::string config_text;               // its contents at planning time (written next to the results)
  control::LocomotionConfig config;      // parsed once: every trial runs with this, whatever happens to the file
  gait::GaitParameters gait;
  std::array<double, kNumPushInstants> instant_times{};
  std::vector<PushTrial> trials;
};
// Validates the sweep, reads the configuration (once) and lists the trials. Throws std::invalid_argument or the
// configuration reader's errors.
PushSweepPlan planPushSweep(const PushSweep& sweep);

struct PushTrialResult {
  PushTrial trial;
  bool success = false;  // not fallen, no safety stop, no leg collision
  bool fallen = false;
  double fall_time = -1.0;  // s, -1 when not fallen
  bool safety_stop = false;
  std::uint64_t collisions = 0;
  int crossing_steps = 0;
  double max_penetration = 0.0;  // m
  double wall_time = 0.0;        // s (not part of the deterministic result)
};
// Everything but the wall time.
[[nodiscard]] bool sameOutcome(const PushTrialResult& a, const PushTrialResult& b);

// One trial is one push scenario run: its options, and its result from the scenario's.
LocomotionScenarioOptions pushTrialOptions(const PushSweepPlan& plan, const PushTrial& trial);
PushTrialResult pushTrialResult(const PushTrial& trial, const LocomotionScenarioResult& result);
PushTrialResult runPushTrial(const PushSweepPlan& plan, const PushTrial& trial);

// Called after every finished trial, one call at a time, with the number of trials done so far.
using PushSweepProgress = std::function<void(std::size_t done, std::size_t total)>;

// Runs every trial of the plan on `threads` worker threads (each takes the next trial index from a shared
// counter); results come back in plan order. The first exception of any trial stops the sweep and is rethrown.
// Throws std::invalid_argument for threads < 1.
std::vector<PushTrialResult> runPushSweep(const PushSweepPlan& plan, int threads,
                                          const PushSweepProgress& progress = {});

struct StrategyTally {
  int trials = 0;
  int successes = 0;
  [[nodiscard]] double rate() const { return trials > 0 ? static_cast<double>(successes) / trials : 0.0; }
};

// Success counts of one group of trials (one instant, or all of them) and, when the sweep ran both the baseline
// and the proposed strategy, the paper's paired ratios over pushes run under both (same force, direction,
// instant and seed):
//   eta_p|b = #(both succeed) / #(baseline succeeds), eta_b|p = #(both succeed) / #(proposed succeeds),
//   improvement = proposed SR / baseline SR - 1.
// A ratio with a zero denominator is absent.
struct PushSweepGroupSummary {
  std::string label;                       // "T1" ... or "all"
  std::vector<StrategyTally> strategies;   // in PushSweep::strategies order
  bool paired = false;                     // baseline and proposed both ran
  int both_succeed = 0;
  std::optional<double> eta_p_given_b, eta_b_given_p, improvement;
};

struct PushSweepSummary {
  std::vector<PushSweepGroupSummary> per_instant;  // in PushSweep::instants order
  PushSweepGroupSummary all;
  // Success rate in [0, 1] over directions and seeds: [instant][strategy][force], in the sweep's orders.
  std::vector<std::vector<std::vector<double>>> rate_by_force;
  // The same over all instants: [strategy][force].
  std::vector<std::vector<double>> rate_by_force_all;
};
// `results` must be runPushSweep(plan, ...)'s output (one result per plan trial, in plan order).
PushSweepSummary summarizePushSweep(const PushSweepPlan& plan, const std::vector<PushTrialResult>& results);

// Command-line spellings. Each throws std::invalid_argument with a message naming `flag` and the text.
std::vector<double> parseValueRange(const std::string& flag, const std::string& text);  // "a:b:step" or "a"
std::vector<PushInstant> parsePushInstants(const std::string& flag, const std::string& text);    // "T1,T3"
std::vector<PushStrategy> parsePushStrategies(const std::string& flag, const std::string& text);  // "baseline,proposed"
int parseCount(const std::string& flag, const std::string& text, int max);                       // 1..max

}  // namespace rmpwbc::sim
