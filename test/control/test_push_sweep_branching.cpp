// The push sweep at scale (sim_host/experiments/push_recovery/push_sweep_branching.hpp): trials branched from a saved lead-in give
// exactly the rows of trials simulated from the start (an independent path: runPushTrial on threads), a killed
// sweep continues from its trials.csv to the same result, shards merge into the one-machine result, and files of
// another sweep, missing or doubled shards, and bad shard specifications are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_branching.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_work_queue.hpp"

namespace {

using namespace rmpwbc::sim;
namespace fs = std::filesystem;

// Two lead-in groups per strategy (T2, T4), two pushes each: 8 trials. 30 N is a nudge; 110 N sideways in a swing
// makes at least some trials fail, so that fall times and crossing steps are part of the rows compared.
PushSweep smallSweep() {
  PushSweep s;
  s.forces = {30.0, 110.0};
  s.directions_deg = {90.0};
  s.instants = {PushInstant::kT2, PushInstant::kT4};
  s.strategies = {PushStrategy::kBaseline, PushStrategy::kProposed};
  s.seeds = 1;
  s.config_path = std::string(RMPWBC_SOURCE_DIR) + "/sim_host/config/pat.cfg";
  return s;
}

std::string rows(const std::vector<PushTrialResult>& results) {
  std::string o;
  for (const PushTrialResult& r : results) o += pushSweepCsvRow(r) + "\n";
  return o;
}

std::vector<PushTrialResult> complete(const BranchedSweepRun& run) {
  std::vector<PushTrialResult> out;
  for (const auto& r : run.results) {
    if (!r) throw std::runtime_error("incomplete run");
    out.push_back(*r);
  }
  return out;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rmpwbc_branching_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// The branched results travel as their CSV rows (the pipe from the trial process and trials.csv carry the row
// text), so the row is what must be equal; sweep.csv holds nothing else.
void expectBranchedRowsEqualUnbranched(const PushSweepPlan* plan_, const std::vector<PushTrialResult>* branched_,
                                       const std::vector<PushTrialResult>* unbranched_, std::size_t progress_calls_) {
  ASSERT_EQ(branched_->size(), plan_->trials.size()) << "incomplete";
  for (std::size_t i = 0; i < plan_->trials.size(); ++i) {
    EXPECT_EQ(pushSweepCsvRow((*branched_)[i]), pushSweepCsvRow((*unbranched_)[i])) << "trial " << i;
  }
  EXPECT_EQ(progress_calls_, plan_->trials.size());
  // Not vacuous: the pushes must change the outcome somewhere, or equal rows would prove nothing about the push.
  int failures = 0;
  for (const PushTrialResult& r : *unbranched_) failures += r.success ? 0 : 1;
  EXPECT_GT(failures, 0) << "every trial recovered: the comparison would not see a lost push";
  EXPECT_LT(failures, static_cast<int>(unbranched_->size()));
}

void expectGroupsShareStrategyInstantAndSeed(const PushSweepPlan* plan_) {
  const auto groups = pushTrialGroups(*plan_);
  EXPECT_EQ(groups.size(), 4u);  // 2 strategies x 2 instants x 1 seed
  std::vector<int> seen(plan_->trials.size(), 0);
  for (const auto& g : groups) {
    for (std::size_t i : g) {
      ++seen[i];
      EXPECT_EQ(plan_->trials[i].strategy, plan_->trials[g.front()].strategy);
      EXPECT_EQ(plan_->trials[i].instant, plan_->trials[g.front()].instant);
      EXPECT_EQ(plan_->trials[i].seed, plan_->trials[g.front()].seed);
    }
  }
  for (int n : seen) EXPECT_EQ(n, 1);
}

TEST(BranchTick, IsTheLastTickEndingAtOrBeforeThePush) {
  const double dt = 0.002;
  for (double t : {0.0, 0.001, 0.002, 2.105, 2.205, 2.3049, 5.0}) {
    const std::int64_t k = branchTick(t, dt);
    EXPECT_LE(static_cast<double>(k) * dt, t) << t;
    EXPECT_GT(static_cast<double>(k + 1) * dt, t) << t;
  }
}

void expectKilledSweepContinuesToTheSameResult(const PushSweepPlan* plan_, const std::string* full_trials_csv_,
                                               const std::vector<PushTrialResult>* unbranched_) {
  // A kill leaves whole lines and possibly a torn last one: keep the header and the first three trials, and half
  // of the fourth line.
  const fs::path folder = scratch("resume");
  fs::create_directories(folder);
  std::istringstream in(*full_trials_csv_);
  std::string text, line;
  for (int i = 0; i < 5 && std::getline(in, line); ++i) text += line + "\n";
  std::getline(in, line);
  text += line.substr(0, line.size() / 2);
  {
    std::ofstream out(folder / "trials.csv", std::ios::binary);
    out << text;
  }
  BranchedSweepOptions o;
  o.jobs = 1;
  o.folder = folder.string();
  std::size_t last_total = 0;
  const BranchedSweepRun run =
      runBranchedPushSweep(*plan_, o, [&](std::size_t, std::size_t total) { last_total = total; });
  EXPECT_EQ(run.resumed, 3u);
  EXPECT_EQ(last_total, plan_->trials.size() - 3);
  ASSERT_TRUE(run.complete());
  EXPECT_EQ(rows(complete(run)), rows(*unbranched_));
  // Running it once more does nothing and changes nothing.
  const BranchedSweepRun again = runBranchedPushSweep(*plan_, o);
  EXPECT_EQ(again.resumed, plan_->trials.size());
  EXPECT_EQ(rows(complete(again)), rows(*unbranched_));
  fs::remove_all(folder);
}

void expectFoldersOfAnotherSweepRefused(const PushSweepPlan* plan_, const std::string* full_trials_csv_) {
  const fs::path folder = scratch("other");
  fs::create_directories(folder);
  {
    std::ofstream out(folder / "trials.csv", std::ios::binary);
    out << *full_trials_csv_;
  }
  PushSweep other = smallSweep();
  other.forces = {30.0, 111.0};
  const PushSweepPlan other_plan = planPushSweep(other);
  BranchedSweepOptions o;
  o.folder = folder.string();
  EXPECT_THROW(runBranchedPushSweep(other_plan, o), std::runtime_error);
  o.shard = PushSweepShard{0, 2};
  EXPECT_THROW(runBranchedPushSweep(*plan_, o), std::runtime_error);
  // A row edited to another force no longer matches its trial.
  std::string edited = *full_trials_csv_;
  const auto pos = edited.find(",30,");
  ASSERT_NE(pos, std::string::npos);
  edited.replace(pos, 4, ",31,");
  {
    std::ofstream out(folder / "trials.csv", std::ios::binary);
    out << edited;
  }
  o.shard = PushSweepShard{};
  EXPECT_THROW(runBranchedPushSweep(*plan_, o), std::runtime_error);
  fs::remove_all(folder);
}

void expectShardsMergeIntoTheOneMachineResult(const PushSweepPlan* plan_,
                                              const std::vector<PushTrialResult>* unbranched_) {
  const fs::path root = scratch("shards");
  std::vector<std::string> folders;
  std::size_t trials = 0;
  for (int i = 0; i < 3; ++i) {  // 3 shards of 4 groups: one shard gets two groups
    BranchedSweepOptions o;
    o.jobs = 1;
    o.shard = PushSweepShard{i, 3};
    o.folder = (root / ("shard-" + std::to_string(i))).string();
    const BranchedSweepRun run = runBranchedPushSweep(*plan_, o);
    EXPECT_TRUE(run.complete());
    trials += run.shard_trials;
    folders.push_back(o.folder);
  }
  EXPECT_EQ(trials, plan_->trials.size());
  PushSweepPlan merged_plan;
  const std::vector<PushTrialResult> merged = mergePushSweepShards({folders[2], folders[0], folders[1]}, merged_plan);
  EXPECT_EQ(pushSweepFingerprint(merged_plan), pushSweepFingerprint(*plan_));
  EXPECT_EQ(rows(merged), rows(*unbranched_));
  // The merged sweep.csv is the one-machine file, byte for byte.
  writePushSweepCsv(merged, (root / "merged.csv").string());
  writePushSweepCsv(*unbranched_, (root / "single.csv").string());
  EXPECT_EQ(readFile(root / "merged.csv"), readFile(root / "single.csv"));

  EXPECT_THROW(mergePushSweepShards({folders[0], folders[1]}, merged_plan), std::runtime_error);  // one missing
  EXPECT_THROW(mergePushSweepShards({folders[0], folders[0], folders[1]}, merged_plan), std::runtime_error);
  EXPECT_THROW(mergePushSweepShards({(root / "nothing").string()}, merged_plan), std::runtime_error);
  fs::remove_all(root);
}

// One test, so that the expensive part (the sweep simulated from the start and branched) runs once: ctest runs
// every test case in its own process.
TEST(BranchedSweep, EqualsUnbranchedResumesRefusesOtherSweepsAndMergesShards) {
  const PushSweepPlan plan = planPushSweep(smallSweep());
  const std::vector<PushTrialResult> unbranched = runPushSweep(plan, 2);
  const fs::path folder = scratch("full");
  BranchedSweepOptions o;
  o.jobs = 2;
  o.folder = folder.string();
  std::size_t calls = 0;
  const std::vector<PushTrialResult> branched =
      complete(runBranchedPushSweep(plan, o, [&](std::size_t, std::size_t) { ++calls; }));
  const std::string trials_csv = readFile(folder / "trials.csv");
  fs::remove_all(folder);
  {
    SCOPED_TRACE("branched rows equal unbranched rows");
    expectBranchedRowsEqualUnbranched(&plan, &branched, &unbranched, calls);
  }
  {
    SCOPED_TRACE("lead-in groups");
    expectGroupsShareStrategyInstantAndSeed(&plan);
  }
  {
    SCOPED_TRACE("resume");
    expectKilledSweepContinuesToTheSameResult(&plan, &trials_csv, &unbranched);
  }
  {
    SCOPED_TRACE("another sweep's folder");
    expectFoldersOfAnotherSweepRefused(&plan, &trials_csv);
  }
  {
    SCOPED_TRACE("shards");
    expectShardsMergeIntoTheOneMachineResult(&plan, &unbranched);
  }
}

// Two workers, one group of four trials: the second worker finds no group to start and joins the first's (its own
// lead-in, trials claimed from the shared counter). Every trial must run exactly once (one progress call each)
// and give the row of the trial simulated from the start.
TEST(BranchedSweep, AWorkerJoiningAGroupGivesTheSameRowsOnce) {
  PushSweep s = smallSweep();
  s.forces = {30.0, 70.0, 90.0, 110.0};
  s.instants = {PushInstant::kT2};
  s.strategies = {PushStrategy::kProposed};
  const PushSweepPlan plan = planPushSweep(s);
  ASSERT_EQ(pushTrialGroups(plan).size(), 1u);
  ASSERT_GE(plan.trials.size(), BranchWorkQueue::kMinTrialsToJoin);
  const std::vector<PushTrialResult> unbranched = runPushSweep(plan, 2);
  const fs::path folder = scratch("join");
  BranchedSweepOptions o;
  o.jobs = 2;
  o.folder = folder.string();
  std::size_t calls = 0;
  const std::vector<PushTrialResult> branched =
      complete(runBranchedPushSweep(plan, o, [&](std::size_t, std::size_t) { ++calls; }));
  fs::remove_all(folder);
  EXPECT_EQ(calls, plan.trials.size());
  EXPECT_EQ(rows(branched), rows(unbranched));
}

// Walking pushes (--walk-vx): branched from a walking lead-in, a trial is the trial walked from the start, and the
// plan written next to the trials (sweep-plan.txt) brings the velocity back (resume, merge).
TEST(BranchedSweep, WalkingTrialsEqualUnbranchedAndThePlanKeepsTheVelocity) {
  PushSweep s = smallSweep();
  s.instants = {PushInstant::kT2};
  s.walk_vx = 0.2;
  const PushSweepPlan plan = planPushSweep(s);
  const std::vector<PushTrialResult> unbranched = runPushSweep(plan, 2);
  const fs::path folder = scratch("walking");
  BranchedSweepOptions o;
  o.jobs = 2;
  o.folder = folder.string();
  const std::vector<PushTrialResult> branched = complete(runBranchedPushSweep(plan, o));
  EXPECT_EQ(rows(branched), rows(unbranched));
  const PushSweepPlan read = readPushSweepPlan(folder.string());
  EXPECT_EQ(read.sweep.walk_vx, 0.2);
  EXPECT_EQ(pushSweepFingerprint(read), pushSweepFingerprint(plan));
  fs::remove_all(folder);
}

TEST(BranchWorkQueue, StartsGroupsInOrderThenJoinsTheOneWithMostTrialsLeft) {
  BranchWorkQueue q({5, 2, 4});
  EXPECT_EQ(q.nextGroup(), 0u);
  EXPECT_EQ(q.nextGroup(), 1u);
  EXPECT_EQ(q.nextGroup(), 2u);
  EXPECT_EQ(q.claimTrial(0), 0u);
  EXPECT_EQ(q.claimTrial(0), 1u);
  EXPECT_EQ(q.nextGroup(), 2u) << "group 2 has 4 unclaimed trials, group 0 has 3";
  EXPECT_EQ(q.claimTrial(2), 0u);
  EXPECT_EQ(q.claimTrial(2), 1u);
  EXPECT_EQ(q.nextGroup(), 0u) << "group 0 now has the most (3) unclaimed trials";
  EXPECT_EQ(q.claimTrial(0), 2u);
  EXPECT_EQ(q.nextGroup(), q.groupCount()) << "2 unclaimed trials are not worth a lead-in";
  EXPECT_EQ(q.claimTrial(1), 0u);
  EXPECT_EQ(q.claimTrial(1), 1u);
  EXPECT_EQ(q.claimTrial(1), 2u) << "claimed out: the group's size";
  EXPECT_EQ(q.claimTrial(1), 2u);
}

TEST(PushSweepShard, ParsesIOverNAndRejectsEverythingElse) {
  const PushSweepShard s = parsePushSweepShard("--shard", "2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad :
       {"", "1", "5/5", "-1/3", "1/0", "a/3", "1/3/4", "1 /3", "1/100001", "99999999999999999999/3"}) {
    EXPECT_THROW(parsePushSweepShard("--shard", bad), std::invalid_argument) << bad;
  }
}

}  // namespace
