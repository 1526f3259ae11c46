// The tuned comparison's machinery: training and held-out seeds disjoint by construction, the search's draws
// reproducible per search seed, the Pareto front and the selection rule on hand-made scores, a tiny tuning run
// reproducible (same seed: same choices and results, whatever the thread count), every parameter settable with
// bad values refused (command-line form and configuration file, with the key and line named).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "firmware/config/config_file.hpp"
#include "sim_host/experiments/self_collision/mc_collision_config_file.hpp"
#include "sim_host/experiments/self_collision/mc_collision_tuning.hpp"

namespace rmpwbc::sim::mc {
namespace {

TEST(McSeedSplit, TrainingAndHeldOutSeedsAreDisjointByConstruction) {
  const SeedSplit split(5, 12);
  const auto train = split.trainingSeeds();
  const auto held = split.heldOutSeeds();
  ASSERT_EQ(train.size(), 5u);
  ASSERT_EQ(held.size(), 12u);
  std::set<std::uint64_t> all(train.begin(), train.end());
  for (std::uint64_t s : held) {
    EXPECT_TRUE(all.insert(s).second) << "seed " << s << " in both";
    EXPECT_TRUE(SeedSplit::isHeldOutSeed(s));
    EXPECT_FALSE(SeedSplit::isTrainingSeed(s));
  }
  for (std::uint64_t s : train) {
    EXPECT_TRUE(SeedSplit::isTrainingSeed(s));
    EXPECT_FALSE(SeedSplit::isHeldOutSeed(s));
  }
  // The largest possible splits still do not meet.
  const SeedSplit big(static_cast<int>(SeedSplit::kHeldOutBase - 1), 10);
  EXPECT_LT(big.trainingSeeds().back(), big.heldOutSeeds().front());
  EXPECT_THROW(SeedSplit(0, 10), std::invalid_argument);
  EXPECT_THROW(SeedSplit(static_cast<int>(SeedSplit::kHeldOutBase), 10), std::invalid_argument);
  EXPECT_THROW(SeedSplit(3, 0), std::invalid_argument);
  EXPECT_NO_THROW(SeedSplit::requireTraining(3));
  EXPECT_THROW(SeedSplit::requireTraining(SeedSplit::kHeldOutBase + 1), std::invalid_argument);
  EXPECT_THROW(SeedSplit::requireHeldOut(3), std::invalid_argument);
  EXPECT_THROW(SeedSplit::requireHeldOut(0), std::invalid_argument);
}

TEST(McTuning, TheTrainingRefusesHeldOutSeeds) {
  TuneSpec spec;
  spec.tune_duration = 0.01;
  const std::vector<Candidate> c = {{"none", CollisionMethod::kNone, MethodParams{}, "baseline"}};
  EXPECT_THROW(runTraining(c, {SeedSplit::kHeldOutBase + 1}, spec, 1), std::invalid_argument);
}

TEST(McSearch, RandomDrawsAreReproduciblePerSeedAndStayInTheirRanges) {
  const MethodParams base;
  const auto a = rmpDraws(base, 20, 7, 1, nullptr);
  const auto b = rmpDraws(base, 20, 7, 1, nullptr);
  const auto c = rmpDraws(base, 20, 8, 1, nullptr);
  ASSERT_EQ(a.size(), 20u);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const SearchRange& r : rmpSearchSpace()) {
      const double va = std::stod(methodParamText(a[i], r.key));
      EXPECT_EQ(methodParamText(a[i], r.key), methodParamText(b[i], r.key)) << r.key;
      EXPECT_GE(va, r.lo * (1 - 1e-12)) << r.key;
      EXPECT_LE(va, r.hi * (1 + 1e-12)) << r.key;
      differ += methodParamText(a[i], r.key) != methodParamText(c[i], r.key);
    }
    EXPECT_EQ(a[i].rmp.ld, base.rmp.ld) << "ld is not searched";
  }
  EXPECT_GT(differ, 0) << "another search seed draws other settings";
  // Stage 2 stays within a quarter of each (log-)range around its centre.
  const auto near = rmpDraws(base, 30, 7, 2, &a[0]);
  for (const MethodParams& p : near)
    for (const SearchRange& r : rmpSearchSpace()) {
      const double v = std::stod(methodParamText(p, r.key));
      const double c0 = std::stod(methodParamText(a[0], r.key));
      const double width = r.log ? std::log(r.hi / r.lo) : r.hi - r.lo;
      const double offset = r.log ? std::abs(std::log(v / c0)) : std::abs(v - c0);
      EXPECT_LE(offset, 0.125 * width * (1 + 1e-9)) << r.key;
    }
}

CandidateScore score(double time, double error, bool free) {
  CandidateScore s;
  s.seeds = 3;
  s.collision_time_mean = time;
  s.collision_time_max = free ? 0.0 : time;
  s.tracking_error_mean = error;
  s.collision_free = free;
  return s;
}

TEST(McSelection, ParetoFrontAndTheRule) {
  // error (mm) / collision time (s): a = (10, 0) b = (5, 0.1) c = (3, 0.3) d = (6, 0.2) dominated by b, e = (12, 0)
  // dominated by a, f = (3, 0.3) equal to c (kept once).
  std::vector<CandidateScore> s = {score(0.0, 0.010, true),  score(0.1, 0.005, false), score(0.3, 0.003, false),
                                   score(0.2, 0.006, false), score(0.0, 0.012, true),  score(0.3, 0.003, false)};
  EXPECT_EQ(paretoFront(s), (std::vector<int>{2, 1, 0}));
  std::string rule;
  EXPECT_EQ(selectCandidate(s, &rule), 0) << "collision-free with the lowest error";
  EXPECT_NE(rule.find("collision-free"), std::string::npos);
  // No collision-free candidate: the knee of the front (scaled to [0, 1], closest to the origin).
  std::vector<CandidateScore> t = {score(1.0, 0.001, false), score(0.2, 0.003, false), score(0.0001, 0.010, false)};
  t[2].collision_free = false;
  EXPECT_EQ(selectCandidate(t, &rule), 1);
  EXPECT_NE(rule.find("knee"), std::string::npos);
  EXPECT_EQ(selectCandidate({}, &rule), -1);
}

TuneSpec tinySpec() {
  TuneSpec spec;
  spec.training_seeds = 1;
  spec.held_out_seeds = 10;
  spec.tune_duration = 0.02;
  spec.eval_duration = 0.02;
  spec.ablation_duration = 0.02;
  spec.fig6_duration = 0.02;
  spec.ablation_periods = {};
  spec.fig6_alphas = {};
  spec.search.apf_kp = {1000};
  spec.search.apf_range = {0.05};
  spec.search.cbf_alpha = {500};
  spec.search.cbf_slack_activation = {0.05};
  spec.search.original_alpha = {200};
  spec.search.rmp_samples = 2;
  spec.search.rmp_refine_samples = 1;
  spec.search.search_seed = 5;
  return spec;
}

TEST(McTuning, ATinyTuningIsReproduciblePerSeedWhateverTheThreadCount) {
  const TuneSpec spec = tinySpec();
  const TuneReport a = runCollisionTuning(spec, 1);
  const TuneReport b = runCollisionTuning(spec, 2);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  ASSERT_EQ(a.choices.size(), tunedVariants().size());
  for (std::size_t i = 0; i < a.choices.size(); ++i) {
    EXPECT_EQ(a.choices[i].variant, tunedVariants()[i]);
    EXPECT_EQ(a.choices[i].selected, b.choices[i].selected) << a.choices[i].variant;
  }
  ASSERT_EQ(a.training_runs.size(), b.training_runs.size());
  for (std::size_t i = 0; i < a.training_runs.size(); ++i)
    EXPECT_EQ(a.training_runs[i].mean_tracking_error, b.training_runs[i].mean_tracking_error) << "run " << i;
  ASSERT_EQ(a.held_out.size(), b.held_out.size());
  std::set<std::uint64_t> held;
  for (std::size_t i = 0; i < a.held_out.size(); ++i) {
    ASSERT_EQ(a.held_out[i].runs.size(), 10u);
    for (std::size_t k = 0; k < a.held_out[i].runs.size(); ++k) {
      EXPECT_EQ(a.held_out[i].runs[k].time_in_collision, b.held_out[i].runs[k].time_in_collision);
      EXPECT_EQ(a.held_out[i].runs[k].mean_tracking_error, b.held_out[i].runs[k].mean_tracking_error);
      held.insert(a.held_out[i].runs[k].seed);
    }
  }
  // Every held-out run used a held-out seed, every training run a training seed.
  EXPECT_EQ(held.size(), 10u);
  for (std::uint64_t s : held) EXPECT_TRUE(SeedSplit::isHeldOutSeed(s));
  for (const TrialResult& r : a.training_runs) EXPECT_TRUE(SeedSplit::isTrainingSeed(r.seed));
  // Stage 2 refined around each variant's stage-1 choice: the CBF's fine alpha grid is there.
  int fine = 0;
  for (const Candidate& c : a.candidates) fine += c.stage == "fine";
  EXPECT_EQ(fine, 12);
  // Another search seed draws other RMP settings.
  TuneSpec other = spec;
  other.search.search_seed = 6;
  EXPECT_NE(firstStageCandidates(other.search, MethodParams{}).back().params.rmp.kd,
            firstStageCandidates(spec.search, MethodParams{}).back().params.rmp.kd);
}

TEST(McTuning, BadSpecsAreRefused) {
  TuneSpec spec = tinySpec();
  spec.held_out_seeds = 9;
  EXPECT_THROW(validateTuneSpec(spec), std::invalid_argument);
  spec = tinySpec();
  spec.tune_duration = 0.0;
  EXPECT_THROW(validateTuneSpec(spec), std::invalid_argument);
  spec = tinySpec();
  spec.search.cbf_alpha = {};
  EXPECT_THROW(validateTuneSpec(spec), std::invalid_argument);
  spec = tinySpec();
  spec.search.rmp_samples = 0;
  EXPECT_THROW(validateTuneSpec(spec), std::invalid_argument);
}

// Parameters: the command-line form.
TEST(McParams, EveryKeyIsSettableAndBadValuesAreRefusedWithTheKeyNamed) {
  MethodParams p;
  setMethodParam(p, "rmp.kd", "60", "cli");
  setMethodParam(p, "cbf.slack", "true", "cli");
  setMethodParam(p, "cbf.activation_distance", "0.05", "cli");
  setMethodParam(p, "wbc.torque_limits", "all", "cli");
  setMethodParam(p, "wbc.attractor_metric", "fixed", "cli");
  EXPECT_EQ(p.rmp.kd, 60.0);
  EXPECT_TRUE(p.cbf_slack.enabled);
  EXPECT_EQ(p.cbf_activation_distance, 0.05);
  EXPECT_EQ(p.torque_limits, collision::TorqueLimitMode::kAllMethods);
  EXPECT_TRUE(p.attractor_metric_fixed_base);
  setMethodParam(p, "cbf.activation_distance", "off", "cli");
  EXPECT_TRUE(std::isinf(p.cbf_activation_distance));
  // Every key reads back to the value it was set to.
  for (const ParamKey& k : methodParamKeys()) {
    MethodParams q;
    const std::string text = methodParamText(p, k.key);
    setMethodParam(q, k.key, text, "roundtrip");
    EXPECT_EQ(methodParamText(q, k.key), text) << k.key;
  }
  const auto refused = [&](const std::string& key, const std::string& value, const std::string& part) {
    try {
      MethodParams q;
      setMethodParam(q, key, value, "cli");
      ADD_FAILURE() << key << " = " << value << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("rmp.kd", "-1", "outside the allowed range");
  refused("rmp.kd", "6o", "not a finite number");
  refused("rmp.kd", "nan", "not a finite number");
  refused("rmp.r", "0", "outside the allowed range");
  refused("cbf.slack", "yes", "not a boolean");
  refused("cbf.activation_distance", "inf", "not a finite number");
  refused("wbc.torque_limits", "cbf", "not one of");
  refused("rmp.kdd", "60", "unknown parameter");
  MethodParams bad;
  bad.rmp.lp = 0.0;
  EXPECT_THROW(validateMethodParams(bad), std::invalid_argument);
  TrialSettings s;
  s.params.apf.range = std::nan("");
  EXPECT_THROW(runTrial(s), std::invalid_argument);
}

// Parameters: the experiment's configuration file (strict: complete, no unknown keys, values in range).
TEST(McParams, TheConfigurationFileIsStrict) {
  MethodParams p;
  p.rmp.kd = 123.0;
  p.cbf_slack.enabled = true;
  Manoeuvre m;
  m.period = 0.1;
  const std::string text = experimentConfigText(p, m);
  MethodParams q;
  Manoeuvre n;
  parseExperimentConfig(text, "test.cfg", q, n);
  EXPECT_EQ(q.rmp.kd, 123.0);
  EXPECT_TRUE(q.cbf_slack.enabled);
  EXPECT_EQ(n.period, 0.1);
  for (const ParamKey& k : methodParamKeys()) EXPECT_EQ(methodParamText(q, k.key), methodParamText(p, k.key)) << k.key;
  const auto refused = [&](const std::string& t, const std::string& part) {
    MethodParams r;
    Manoeuvre mm;
    try {
      parseExperimentConfig(t, "test.cfg", r, mm);
      ADD_FAILURE() << "accepted:\n" << t;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    EXPECT_EQ(r.rmp.kd, MethodParams{}.rmp.kd) << "a refused file changes nothing";
  };
  std::string missing = text;
  missing.erase(missing.find("kd = "), missing.find('\n', missing.find("kd = ")) - missing.find("kd = ") + 1);
  refused(missing, "rmp.kd");
  refused(text + "\n[extra]\nkey = 1\n", "extra.key");
  std::string out_of_range = text;
  out_of_range.replace(out_of_range.find("kd = 123"), 8, "kd = -5");
  refused(out_of_range, "rmp.kd");
  std::string bad_word = text;
  bad_word.replace(bad_word.find("slack = true"), 12, "slack = maybe");
  refused(bad_word, "cbf.slack");
}

}  // namespace
}  // namespace rmpwbc::sim::mc
