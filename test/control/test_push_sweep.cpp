// The push-recovery sweep (sim_host/experiments/push_recovery/push_sweep.hpp) on a tiny grid: 2 forces x 1 direction x 1 instant x
// 2 strategies. Checks what must hold whatever the controller's tuning: the push instants are the phase middles
// the gait scheduler itself produces, results do not depend on the number of threads, the summary's success
// rates and paired ratios equal a recount from the written per-trial table, and bad sweep descriptions are
// rejected with an exception instead of running.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/gait/gait_scheduler.hpp"
#include "sim_host/scenarios/pat_locomotion_scenario.hpp"
#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_branching.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_figures.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"

namespace {

using namespace rmpwbc::sim;
namespace gait = rmpwbc::gait;

std::string patConfig() { return std::string(RMPWBC_SOURCE_DIR) + "/sim_host/config/pat.cfg"; }

// 20 N is a nudge; 100 N toward the stance foot (90 deg) in the right swing (with pat.cfg as tuned) is recovered by
// the proposed strategy and not by the baseline, which falls (seed 1), so the two strategies part ways and the ratios
// are not trivially 1; TrialEqualsTheSinglePushScenarioWithTheSameSeed needs that fall. (Backward-right, 315 deg,
// stopped telling the strategies apart when TVR's pull toward the reference was saturated at 0.15 m.)
PushSweep tinySweep() {
  PushSweep s;
  s.forces = {20.0, 100.0};
  s.directions_deg = {90.0};
  s.instants = {PushInstant::kT2};
  s.strategies = {PushStrategy::kBaseline, PushStrategy::kProposed};
  s.seeds = 1;
  s.config_path = patConfig();
  return s;
}

class TinyPushSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plan_ = new PushSweepPlan(planPushSweep(tinySweep()));
    one_thread_ = new std::vector<PushTrialResult>(runPushSweep(*plan_, 1));
    std::size_t calls = 0, last = 0;
    two_threads_ = new std::vector<PushTrialResult>(runPushSweep(*plan_, 2, [&](std::size_t done, std::size_t total) {
      ++calls;
      EXPECT_EQ(done, last + 1);  // serialised and counted in order, whichever thread finished
      EXPECT_EQ(total, plan_->trials.size());
      last = done;
    }));
    progress_calls_ = calls;
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete one_thread_;
    delete two_threads_;
  }
  static PushSweepPlan* plan_;
  static std::vector<PushTrialResult>* one_thread_;
  static std::vector<PushTrialResult>* two_threads_;
  static std::size_t progress_calls_;
};
PushSweepPlan* TinyPushSweep::plan_ = nullptr;
std::vector<PushTrialResult>* TinyPushSweep::one_thread_ = nullptr;
std::vector<PushTrialResult>* TinyPushSweep::two_threads_ = nullptr;
std::size_t TinyPushSweep::progress_calls_ = 0;

std::string describe(const PushTrialResult& r) {
  std::ostringstream o;
  o << toString(r.trial.strategy) << " " << r.trial.force << " N at " << r.trial.push_time << " s: success "
    << r.success << " fallen " << r.fallen << " (" << r.fall_time << " s) collisions " << r.collisions
    << " crossing " << r.crossing_steps;
  return o.str();
}

TEST_F(TinyPushSweep, PlanListsEveryTrialStrategyInnermost) {
  ASSERT_EQ(plan_->trials.size(), 4u);
  const double t2 = plan_->instant_times[static_cast<std::size_t>(PushInstant::kT2)];
  const std::vector<std::pair<double, PushStrategy>> expected = {{20.0, PushStrategy::kBaseline},
                                                                 {20.0, PushStrategy::kProposed},
                                                                 {100.0, PushStrategy::kBaseline},
                                                                 {100.0, PushStrategy::kProposed}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(plan_->trials[i].force, expected[i].first);
    EXPECT_EQ(plan_->trials[i].strategy, expected[i].second);
    EXPECT_EQ(plan_->trials[i].push_time, t2);
    EXPECT_EQ(plan_->trials[i].seed, 1u);
    EXPECT_EQ(plan_->trials[i].direction_deg, 90.0);
  }
}

TEST_F(TinyPushSweep, ResultsAreTheSameOnOneAndTwoThreads) {
  ASSERT_EQ(one_thread_->size(), plan_->trials.size());
  ASSERT_EQ(two_threads_->size(), plan_->trials.size());
  EXPECT_EQ(progress_calls_, plan_->trials.size());
  for (std::size_t i = 0; i < one_thread_->size(); ++i) {
    EXPECT_TRUE(sameOutcome((*one_thread_)[i], (*two_threads_)[i]))
        << "trial " << i << "\n  1 thread:  " << describe((*one_thread_)[i]) << "\n  2 threads: "
        << describe((*two_threads_)[i]);
    EXPECT_EQ((*one_thread_)[i].trial.seed, plan_->trials[i].seed);
  }
}

TEST_F(TinyPushSweep, TrialEqualsTheSinglePushScenarioWithTheSameSeed) {
  // The sweep's promise: any row can be re-run with pat-sim push and the same seed.
  const PushTrialResult& r = (*one_thread_)[2];  // 100 N, baseline
  LocomotionScenarioOptions o;
  o.scenario = "push";
  o.config_path = patConfig();
  o.seed = r.trial.seed;
  o.strategy = r.trial.strategy;
  o.push_force = r.trial.force;
  o.push_direction_deg = r.trial.direction_deg;
  o.push_start = r.trial.push_time;
  o.push_duration = plan_->sweep.push_duration;
  o.duration = r.trial.push_time + plan_->sweep.evaluation_window;
  // pat-sim push runs on for 0.5 s after a fall (time_after_fall, so that the fall shows in its log), the sweep's
  // trial ends at the fall: the rows agree all the same, because the result counts until the fall.
  ASSERT_EQ(o.time_after_fall, 0.5);
  ASSERT_EQ(pushTrialOptions(*plan_, r.trial).time_after_fall, 0.0);
  const LocomotionScenarioResult single = runLocomotionScenario(o);
  EXPECT_TRUE(r.fallen) << "trial 2 (100 N, baseline) was meant to fall, so that the runs differ in length: " << describe(r);
  EXPECT_GT(single.simulated_time, single.fall_time + 0.45);
  EXPECT_EQ(single.success(), r.success) << describe(r);
  EXPECT_EQ(single.fallen, r.fallen);
  EXPECT_EQ(single.fall_time, r.fall_time);
  EXPECT_EQ(single.safety_stop, r.safety_stop);
  EXPECT_EQ(single.self_collisions, r.collisions);
  EXPECT_EQ(single.crossing_steps, r.crossing_steps);
  EXPECT_EQ(single.max_penetration, r.max_penetration);
}

// Recounts success rates and the paired ratios from sweep.csv as written, keyed by the push (force, direction,
// instant, seed), without the summary code's assumption that paired rows are adjacent.
TEST_F(TinyPushSweep, SummaryEqualsARecountOfTheWrittenTable) {
  const PushSweepSummary summary = summarizePushSweep(*plan_, *one_thread_);
  const auto dir = std::filesystem::path(RMPWBC_BINARY_DIR) / "test_outputs" / "push_sweep";
  writePushSweepOutputs(*plan_, *one_thread_, summary, PushSweepRunInfo{1, 0.0}, dir.string());
  for (const char* f : {"sweep.csv", "sweep.json", "sweep.svg", "sweep.cfg"}) {
    ASSERT_TRUE(std::filesystem::exists(dir / f)) << f;
  }

  std::ifstream cfg(dir / "sweep.cfg");
  std::stringstream cfg_text;
  cfg_text << cfg.rdbuf();
  EXPECT_EQ(cfg_text.str(), plan_->config_text);  // the configuration the trials ran with

  std::ifstream csv(dir / "sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("strategy,force_n,direction_deg,instant,push_time_s,seed,success,", 0), 0u) << line;
  using Push = std::tuple<double, double, std::string, std::string>;
  std::map<Push, std::map<std::string, bool>> outcomes;
  std::map<std::string, int> trials, successes;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 13u) << line;
    const bool success = cells[6] == "1";
    outcomes[Push{std::stod(cells[1]), std::stod(cells[2]), cells[3], cells[5]}][cells[0]] = success;
    ++trials[cells[0]];
    successes[cells[0]] += success ? 1 : 0;
    ++rows;
  }
  ASSERT_EQ(rows, 4);
  int both = 0;
  for (const auto& [push, by_strategy] : outcomes) {
    ASSERT_EQ(by_strategy.size(), 2u);
    both += by_strategy.at("baseline") && by_strategy.at("proposed") ? 1 : 0;
  }
  const int b = successes["baseline"], p = successes["proposed"];
  std::cout << "tiny sweep: baseline " << b << "/" << trials["baseline"] << ", proposed " << p << "/"
            << trials["proposed"] << ", both " << both << "\n";
  for (const PushTrialResult& r : *one_thread_) std::cout << "  " << describe(r) << "\n";

  for (const PushSweepGroupSummary* g : {&summary.all, &summary.per_instant.at(0)}) {
    ASSERT_TRUE(g->paired);
    ASSERT_EQ(g->strategies.size(), 2u);
    EXPECT_EQ(g->strategies[0].trials, trials["baseline"]);
    EXPECT_EQ(g->strategies[0].successes, b);
    EXPECT_EQ(g->strategies[1].trials, trials["proposed"]);
    EXPECT_EQ(g->strategies[1].successes, p);
    EXPECT_EQ(g->both_succeed, both);
    EXPECT_EQ(g->eta_p_given_b.has_value(), b > 0);
    EXPECT_EQ(g->eta_b_given_p.has_value(), p > 0);
    if (b > 0) {
      EXPECT_DOUBLE_EQ(*g->eta_p_given_b, static_cast<double>(both) / b);
      EXPECT_DOUBLE_EQ(*g->improvement, (static_cast<double>(p) / trials["proposed"]) /
                                                (static_cast<double>(b) / trials["baseline"]) -
                                            1.0);
    }
    if (p > 0) {
      EXPECT_DOUBLE_EQ(*g->eta_b_given_p, static_cast<double>(both) / p);
    }
  }
  // Success vs force: one push per (force, strategy) here, so each rate is that trial's outcome.
  for (std::size_t f = 0; f < 2; ++f) {
    for (std::size_t s = 0; s < 2; ++s) {
      const double expected = (*one_thread_)[2 * f + s].success ? 1.0 : 0.0;
      EXPECT_EQ(summary.rate_by_force.at(0).at(s).at(f), expected);
      EXPECT_EQ(summary.rate_by_force_all.at(s).at(f), expected);
    }
  }
  const std::string table = formatPushSweepTable(*plan_, summary);
  EXPECT_NE(table.find("eta_b|p"), std::string::npos) << table;
  EXPECT_NE(table.find("T2"), std::string::npos) << table;
}

// Walking pushes (pat-sim sweep --walk-vx): 0 is the stepping-in-place sweep, row for row (the same trials, the same
// options: no walk command at all) and with the same plan text (so the same fingerprint and trials.csv header).
TEST_F(TinyPushSweep, WalkVelocityZeroGivesTheSameRows) {
  PushSweep zero = tinySweep();
  zero.walk_vx = 0.0;
  const PushSweepPlan plan = planPushSweep(zero);
  EXPECT_EQ(describePushSweep(plan), describePushSweep(*plan_));
  EXPECT_EQ(describePushSweep(plan).find("walk_vx"), std::string::npos);
  for (const PushTrial& t : plan.trials) EXPECT_TRUE(pushTrialOptions(plan, t).walk_profile.empty());
  const std::vector<PushTrialResult> rows = runPushSweep(plan, 1);
  ASSERT_EQ(rows.size(), one_thread_->size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(pushSweepCsvRow(rows[i]), pushSweepCsvRow((*one_thread_)[i])) << "trial " << i;
  }
}

// While walking at 0.2 m/s: every trial walks from the start (one command at 0 s, as pat-sim walk --vx 0.2), the
// push comes at the same instant of the same gait, the robot has covered ground by then, and the plan (sweep-plan.txt,
// its fingerprint) and sweep.json record the velocity.
TEST(WalkingPushSweep, TrialsWalkForwardAndThePlanRecordsTheVelocity) {
  PushSweep s = tinySweep();
  s.forces = {20.0};
  s.walk_vx = 0.2;
  const PushSweepPlan plan = planPushSweep(s);
  const PushSweepPlan still = planPushSweep(tinySweep());
  EXPECT_EQ(plan.instant_times, still.instant_times);  // the instants are the gait's, whatever the velocity
  EXPECT_NE(describePushSweep(plan).find("walk_vx = 0.2"), std::string::npos) << describePushSweep(plan);
  EXPECT_NE(pushSweepFingerprint(plan), pushSweepFingerprint(still));
  ASSERT_EQ(plan.trials.size(), 2u);
  const LocomotionScenarioOptions o = pushTrialOptions(plan, plan.trials[1]);  // proposed, 20 N
  ASSERT_EQ(o.walk_profile.size(), 1u);
  EXPECT_EQ(o.walk_profile[0].time, 0.0);
  EXPECT_EQ(o.walk_profile[0].vx, 0.2);
  EXPECT_EQ(o.walk_profile[0].vy, 0.0);
  EXPECT_EQ(o.walk_profile[0].yaw_rate, 0.0);
  const LocomotionScenarioResult r = runLocomotionScenario(o);
  EXPECT_TRUE(r.success()) << "a 20 N nudge while walking: fallen " << r.fallen << ", collisions "
                           << r.self_collisions;
  // Walking, not stepping in place: the CoM moved forward at roughly the command by the end of the window.
  ASSERT_GE(r.touchdown_poses.size(), 4u);
  const TouchdownPose& last = r.touchdown_poses.back();
  EXPECT_GT(last.com.x(), 0.5 * 0.2 * (last.time - 2.0)) << "m at " << last.time << " s";
  EXPECT_EQ(pushTrialResult(plan.trials[1], r).success, runPushTrial(plan, plan.trials[1]).success);
  // The outputs say it.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rmpwbc_walking_sweep_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::vector<PushTrialResult> results = runPushSweep(plan, 1);
  writePushSweepOutputs(plan, results, summarizePushSweep(plan, results), PushSweepRunInfo{}, dir.string());
  std::ifstream json(dir / "sweep.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"walk_vx_mps\": 0.2"), std::string::npos) << text.str();
  std::ifstream md(dir / "sweep_vs_paper.md");
  std::string first;
  std::getline(md, first);
  EXPECT_NE(first.find("walking forward at 0.2 m/s"), std::string::npos) << first;
  std::filesystem::remove_all(dir);
  // Out-of-range velocities are refused.
  s.walk_vx = std::nan("");
  EXPECT_THROW(planPushSweep(s), std::invalid_argument);
  s.walk_vx = 11.0;
  EXPECT_THROW(planPushSweep(s), std::invalid_argument);
}

// The summary on made-up outcomes where every ratio differs: independent of what the controller does.
TEST_F(TinyPushSweep, RatiosOnSyntheticOutcomes) {
  std::vector<PushTrialResult> results = *one_thread_;
  // 20 N: both succeed; 100 N: baseline fails, proposed succeeds.
  const bool outcome[4] = {true, true, false, true};
  for (std::size_t i = 0; i < 4; ++i) results[i].success = outcome[i];
  const PushSweepSummary s = summarizePushSweep(*plan_, results);
  EXPECT_EQ(s.all.both_succeed, 1);
  EXPECT_DOUBLE_EQ(*s.all.eta_p_given_b, 1.0);
  EXPECT_DOUBLE_EQ(*s.all.eta_b_given_p, 0.5);
  EXPECT_DOUBLE_EQ(*s.all.improvement, 1.0);
  EXPECT_DOUBLE_EQ(s.all.strategies[0].rate(), 0.5);
  EXPECT_DOUBLE_EQ(s.all.strategies[1].rate(), 1.0);
  // Nobody succeeds: the ratios are undefined, not 0 or NaN.
  for (PushTrialResult& r : results) r.success = false;
  const PushSweepSummary none = summarizePushSweep(*plan_, results);
  EXPECT_FALSE(none.all.eta_p_given_b.has_value());
  EXPECT_FALSE(none.all.eta_b_given_p.has_value());
  EXPECT_FALSE(none.all.improvement.has_value());
  // Results that are not the plan's are refused.
  results.pop_back();
  EXPECT_THROW(summarizePushSweep(*plan_, results), std::invalid_argument);
}

// The Fig. 4(b) count on made-up outcomes: a seed counts only when all three strategies do their part.
TEST(Fig4bCases, CountTheSeedsWhereEveryStrategyDoesItsPart) {
  const auto trial = [](PushStrategy s, std::uint64_t seed, bool success, int crossings, std::uint64_t collisions) {
    PushTrialResult r;
    r.trial = PushTrial{s, 40.0, 90.0, PushInstant::kT2, 2.462, seed};
    r.success = success;
    r.fallen = !success && collisions == 0;
    r.crossing_steps = crossings;
    r.collisions = collisions;
    return r;
  };
  using S = PushStrategy;
  const std::vector<PushTrialResult> results = {
      // seed 1: the case
      trial(S::kBaseline, 1, false, 0, 0), trial(S::kProposed, 1, true, 1, 0), trial(S::kNoAvoidance, 1, false, 1, 2),
      // seed 2: the proposed strategy collides too
      trial(S::kBaseline, 2, false, 0, 0), trial(S::kProposed, 2, false, 1, 1), trial(S::kNoAvoidance, 2, false, 1, 1),
      // seed 3: the baseline recovers
      trial(S::kBaseline, 3, true, 0, 0), trial(S::kProposed, 3, true, 1, 0), trial(S::kNoAvoidance, 3, false, 1, 1),
      // seed 4: no-avoidance collides without crossing
      trial(S::kBaseline, 4, false, 0, 0), trial(S::kProposed, 4, true, 1, 0), trial(S::kNoAvoidance, 4, false, 0, 1),
      // seed 5: no no-avoidance run, not counted
      trial(S::kBaseline, 5, false, 0, 0), trial(S::kProposed, 5, true, 1, 0)};
  const std::vector<Fig4bRow> rows = fig4bCases(results);
  ASSERT_EQ(rows.size(), 1u);
  const Fig4bRow& r = rows[0];
  EXPECT_EQ(r.instant, PushInstant::kT2);
  EXPECT_EQ(r.force, 40.0);
  EXPECT_EQ(r.direction_deg, 90.0);
  EXPECT_EQ(r.seeds, 4);
  EXPECT_EQ(r.cases, 1);
  EXPECT_EQ(r.baseline.recovered, 1);
  EXPECT_EQ(r.baseline.fell, 3);
  EXPECT_EQ(r.proposed.recovered, 3);
  EXPECT_EQ(r.proposed.crossed, 4);
  EXPECT_EQ(r.proposed.collided, 1);
  EXPECT_EQ(r.no_avoidance.crossed, 3);
  EXPECT_EQ(r.no_avoidance.collided, 4);
  EXPECT_NE(formatFig4bCases(rows).find("| T2 | 90 | 40 | 1 of 4 | 3 / 0 | 3 / 4 / 1 | 0 / 3 / 4 |"), std::string::npos)
      << formatFig4bCases(rows);
  // Without no-avoidance in the sweep there is nothing to count.
  std::vector<PushTrialResult> two;
  for (const PushTrialResult& x : results) {
    if (x.trial.strategy != S::kNoAvoidance) two.push_back(x);
  }
  EXPECT_TRUE(fig4bCases(two).empty());
}

// The instants against an independent reading of the scheduler: step it tick by tick from the gait start and
// note where the swings begin and end.
TEST(PushInstants, AreThePhaseMiddlesTheSchedulerProduces) {
  const gait::GaitParameters p = rmpwbc::control::loadLocomotionConfig(patConfig()).gait;
  const double control_period = 0.002;
  const std::array<double, 4> t = pushInstantTimes(p, 0.1, control_period, 2.0);
  gait::GaitScheduler scheduler;
  ASSERT_EQ(scheduler.setParameters(p), gait::ConfigError::kNone);
  const double h = 1e-4;
  std::vector<std::pair<double, double>> swings[2];  // per foot: [start, end)
  bool both_down_at[4] = {false, false, false, false};
  bool was_swing[2] = {false, false};
  for (long k = 0; k * h < 3.0; ++k) {
    const double time = 0.1 + static_cast<double>(k) * h;
    const gait::GaitState& s =
        scheduler.update(time, k == 0 ? gait::GaitCommand{gait::CommandType::kStepInPlace, {}} : gait::GaitCommand{});
    for (int f = 0; f < 2; ++f) {
      const bool swing = !s.feet[static_cast<std::size_t>(f)].in_contact;
      if (swing && !was_swing[f]) swings[f].push_back({time, 0.0});
      if (!swing && was_swing[f]) swings[f].back().second = time;
      was_swing[f] = swing;
    }
    for (int i : {0, 2}) {
      if (std::abs(time - t[static_cast<std::size_t>(i)]) < 0.5 * h) {
        both_down_at[i] = s.feet[0].in_contact && s.feet[1].in_contact;
      }
    }
  }
  const int first = gait::index(p.first_swing_foot), second = 1 - first;
  auto swingContaining = [](const std::vector<std::pair<double, double>>& list, double time) {
    for (const auto& w : list) {
      if (time >= w.first && time < w.second) return w;
    }
    return std::pair<double, double>{-1.0, -1.0};
  };
  const auto t2 = swingContaining(swings[first], t[1]);
  const auto t4 = swingContaining(swings[second], t[3]);
  EXPECT_NEAR(t[1], 0.5 * (t2.first + t2.second), 2 * h);
  EXPECT_NEAR(t[3], 0.5 * (t4.first + t4.second), 2 * h);
  EXPECT_TRUE(both_down_at[0]);
  EXPECT_TRUE(both_down_at[2]);
  // T1 and T3 are the middles of the gaps between consecutive swings.
  const auto before_t2 = swingContaining(swings[second], t2.first - p.period / 2 + p.swingDuration() / 2);
  EXPECT_NEAR(t[0], 0.5 * (before_t2.second + t2.first), 2 * h);
  EXPECT_NEAR(t[2], 0.5 * (t2.second + t4.first), 2 * h);
  // In the first cycle starting after 2 s, in order, half a period apart.
  EXPECT_GE(t[0] + p.load_duration, 2.0);
  EXPECT_LT(t[0], 2.0 + p.period);
  EXPECT_NEAR(t[2] - t[0], p.period / 2, 1e-12);
  EXPECT_NEAR(t[3] - t[1], p.period / 2, 1e-12);
  // The single push scenario's default is T2 (the middle of the right swing) of the shipped gait.
  EXPECT_EQ(p.first_swing_foot, gait::Foot::kRight);
  const double push_default = rmpwbc::sim::LocomotionScenarioOptions{}.push_start;
  EXPECT_GE(push_default, t2.first);
  EXPECT_LT(push_default, t2.second);
  EXPECT_NEAR(push_default, t[1], 1e-3);
  EXPECT_EQ(describePushInstant(PushInstant::kT2, p), "right swing");
}

TEST(PushInstants, FollowTheGaitParameters) {
  gait::GaitParameters p;  // the scheduler's defaults, not pat.cfg
  p.first_swing_foot = gait::Foot::kLeft;
  p.dual_support_duration = 0.0;
  p.unload_duration = 0.01;
  p.load_duration = 0.03;  // T1's window starts before the cycle does
  const std::array<double, 4> t = pushInstantTimes(p, 0.3, 0.002, 1.0);
  const double cycle = 0.3 + 2 * p.period;  // first cycle start at or after 1 s
  EXPECT_NEAR(t[0], cycle + 0.5 * (0.01 - 0.03), 1e-12);
  EXPECT_NEAR(t[1], cycle + 0.01 + 0.5 * p.swingDuration(), 1e-12);
  EXPECT_EQ(describePushInstant(PushInstant::kT2, p), "left swing");
  EXPECT_EQ(describePushInstant(PushInstant::kT1, p), "double stance, left swing next");
  // Never the first cycle of stepping, even when asked for t = 0.
  EXPECT_GT(pushInstantTimes(p, 0.3, 0.002, 0.0)[0], 0.3 + 0.5 * p.period);
  gait::GaitParameters broken = p;
  broken.period = -1.0;
  EXPECT_THROW(pushInstantTimes(broken, 0.3, 0.002, 1.0), std::invalid_argument);
}

TEST(PushSweepSpec, RangesParseInclusively) {
  EXPECT_EQ(parseValueRange("--forces", "10:100:10").size(), 10u);
  EXPECT_EQ(parseValueRange("--forces", "10:100:10").back(), 100.0);
  EXPECT_EQ(parseValueRange("--directions", "0:315:45").size(), 8u);
  const std::vector<double> tenths = parseValueRange("--x", "0:0.3:0.1");
  ASSERT_EQ(tenths.size(), 4u);
  EXPECT_NEAR(tenths.back(), 0.3, 1e-12);
  EXPECT_EQ(parseValueRange("--x", "50"), std::vector<double>{50.0});
  EXPECT_EQ(parseValueRange("--x", "5:5:1"), std::vector<double>{5.0});
  EXPECT_EQ(parsePushInstants("--instants", "t4,T1"), (std::vector<PushInstant>{PushInstant::kT4, PushInstant::kT1}));
  EXPECT_EQ(parsePushStrategies("--strategies", "no-avoidance,proposed"),
            (std::vector<PushStrategy>{PushStrategy::kNoAvoidance, PushStrategy::kProposed}));
  EXPECT_EQ(parseCount("--seeds", "3", 10), 3);
}

TEST(PushSweepSpec, BadSpecsAreRejected) {
  for (const char* text : {"10:100:0", "10:100:-5", "100:10:10", "10:100", "10:100:10:1", "", "a:b:c", "10:100:x",
                           "nan:100:10", "inf", "1e999", "0:1e9:1e-3", "10::10", ":"}) {
    EXPECT_THROW(parseValueRange("--forces", text), std::invalid_argument) << "'" << text << "'";
  }
  try {
    parseValueRange("--forces", "10:100:0");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--forces"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
  }
  for (const char* text : {"T5", "T0", "T1,T1", "", "T1,", "T1;T2", "all"}) {
    EXPECT_THROW(parsePushInstants("--instants", text), std::invalid_argument) << "'" << text << "'";
  }
  for (const char* text : {"fast", "baseline,baseline", "", "baseline,", "Baseline"}) {
    EXPECT_THROW(parsePushStrategies("--strategies", text), std::invalid_argument) << "'" << text << "'";
  }
  for (const char* text : {"0", "-1", "", "abc", "5x", "1.5", "11", "99999999999999999999"}) {
    EXPECT_THROW(parseCount("--seeds", text, 10), std::invalid_argument) << "'" << text << "'";
  }

  auto rejected = [](PushSweep s) {
    try {
      validatePushSweep(s);
    } catch (const std::invalid_argument&) {
      return true;
    }
    return false;
  };
  EXPECT_FALSE(rejected(PushSweep{}));
  PushSweep s;
  s.forces.clear();
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.forces = {-10.0};
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.directions_deg = {std::nan("")};
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.instants = {PushInstant::kT2, PushInstant::kT2};
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.strategies.clear();
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.seeds = 0;
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.push_duration = 0.0;
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.evaluation_window = -3.0;
  EXPECT_TRUE(rejected(s));
  s = PushSweep{};
  s.seeds = 100000;  // 320 pushes x 2 strategies x 1e5 seeds
  EXPECT_TRUE(rejected(s));

  PushSweep missing_config = tinySweep();
  missing_config.config_path = "/nonexistent/pat.cfg";
  EXPECT_ANY_THROW(planPushSweep(missing_config));
  const PushSweepPlan plan = planPushSweep(tinySweep());
  EXPECT_THROW(runPushSweep(plan, 0), std::invalid_argument);
}

}  // namespace
