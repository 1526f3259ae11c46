#include "sim_host/experiments/push_recovery/push_sweep_branching.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "sim_host/experiments/push_recovery/push_sweep_outputs.hpp"
#include "sim_host/experiments/push_recovery/push_sweep_work_queue.hpp"
#include "sim_host/simulation/simulation.hpp"

namespace rmpwbc::sim {
namespace {

constexpr const char* kTrialsFile = "trials.csv";
constexpr const char* kPlanFile = "sweep-plan.txt";
constexpr const char* kConfigFile = "sweep.cfg";

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string shardText(const PushSweepShard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

std::string trialsHeader(const PushSweepPlan& plan, const PushSweepShard& shard) {
  return "# rmpwbc push sweep " + pushSweepFingerprint(plan) + " shard " + shardText(shard);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  for (;;) {
    const std::string::size_type end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return parts;
    begin = end + 1;
  }
}

std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeWholeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

bool parseUnsigned(const std::string& text, unsigned long long& value) {
  if (text.empty() || text[0] < '0' || text[0] > '9') return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtoull(text.c_str(), &end, 10);
  return *end == '\0' && errno == 0;
}

bool parseDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return *end == '\0' && errno == 0;
}

// One trials.csv row ("index,<sweep.csv row>") back into a result; nullopt unless it is well formed, names a
// trial of the plan, and prints back to exactly the same text (so a merged sweep.csv equals the original).
std::optional<std::pair<std::size_t, PushTrialResult>> parseTrialLine(const PushSweepPlan& plan,
                                                                      const std::string& line) {
  const std::vector<std::string> f = split(line, ',');
  if (f.size() != 14) return std::nullopt;
  unsigned long long index = 0, collisions = 0, crossing = 0;
  double fall_time = 0.0, penetration = 0.0;
  if (!parseUnsigned(f[0], index) || index >= plan.trials.size()) return std::nullopt;
  if (!parseDouble(f[9], fall_time) || !parseUnsigned(f[11], collisions) || !parseUnsigned(f[12], crossing) ||
      !parseDouble(f[13], penetration)) {
    return std::nullopt;
  }
  auto flag = [](const std::string& s, bool& b) {
    if (s != "0" && s != "1") return false;
    b = s == "1";
    return true;
  };
  PushTrialResult r;
  r.trial = plan.trials[index];
  if (!flag(f[7], r.success) || !flag(f[8], r.fallen) || !flag(f[10], r.safety_stop)) return std::nullopt;
  r.fall_time = fall_time;
  r.collisions = collisions;
  r.crossing_steps = static_cast<int>(crossing);
  r.max_penetration = penetration;
  if (std::to_string(index) + "," + pushSweepCsvRow(r) != line) return std::nullopt;
  return std::make_pair(static_cast<std::size_t>(index), r);
}

// Group index of every trial.
std::vector<std::size_t> groupOfTrial(const PushSweepPlan& plan) {
  std::vector<std::size_t> of(plan.trials.size());
  const std::vector<std::vector<std::size_t>> groups = pushTrialGroups(plan);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t i : groups[g]) of[i] = g;
  }
  return of;
}

void validateShard(const PushSweepShard& s) {
  if (s.count < 1 || s.index < 0 || s.index >= s.count) throw std::invalid_argument("invalid shard " + shardText(s));
}

void writeAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

// In a worker process: runs the lead-in of group `group` (plan indices `trials`) and, at the branch tick, forks one
// child per trial it claims from `queue` (other workers may claim trials of the same group). Each child writes
// its row ("index,row\n", one write: pipe writes up to PIPE_BUF are atomic) to `results_fd` and exits; the worker
// waits for it before claiming the next, so a worker holds one trial at a time. Lines starting with '!' report a
// failure.
void runGroupInWorker(const PushSweepPlan& plan, const std::vector<std::size_t>& trials, std::size_t group,
                      BranchWorkQueue& queue, int results_fd) {
  const PushTrial& first = plan.trials[trials.front()];
  LocomotionScenarioOptions o = pushTrialOptions(plan, first);
  o.push_force = 0.0;  // the lead-in has no push; each child adds its own
  o.branch_tick = branchTick(first.push_time, SimulationSettings{}.control_period);
  std::optional<std::size_t> child_trial;
  std::string failure;
  bool branched = false;
  o.on_branch = [&](PatSimulation& sim) {
    branched = true;
    for (std::size_t k = queue.claimTrial(group); k < trials.size(); k = queue.claimTrial(group)) {
      const std::size_t index = trials[k];
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid < 0) {
        failure = "fork failed: " + std::string(std::strerror(errno));
        return false;
      }
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed sweep leaves no trial running
        const PushTrial& t = plan.trials[index];
        const double a = t.direction_deg * std::numbers::pi / 180.0;
        sim.addBasePush(
            BasePush{t.force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), t.push_time, plan.sweep.push_duration});
        child_trial = index;
        return true;  // the child goes on with the run as this trial
      }
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        failure = "the process of trial " + std::to_string(index) + " ended abnormally (status " +
                  std::to_string(status) + ")";
        return false;
      }
    }
    return false;  // every trial has run from here: the lead-in is done
  };
  try {
    const LocomotionScenarioResult r = runLocomotionScenario(o);
    if (child_trial) {
      writeAll(results_fd, std::to_string(*child_trial) + "," +
                               pushSweepCsvRow(pushTrialResult(plan.trials[*child_trial], r)) + "\n");
      std::fflush(nullptr);
      ::_exit(0);
    }
    if (!failure.empty()) {
      writeAll(results_fd, "!" + failure + "\n");
      return;
    }
    if (!branched) {
      // The lead-in ended (fell or stopped) before any push: every trial of the group ends exactly so, as the
      // unbranched run would, whose push had not started yet.
      for (std::size_t k = queue.claimTrial(group); k < trials.size(); k = queue.claimTrial(group)) {
        const std::size_t index = trials[k];
        writeAll(results_fd,
                 std::to_string(index) + "," + pushSweepCsvRow(pushTrialResult(plan.trials[index], r)) + "\n");
      }
    }
  } catch (const std::exception& e) {
    writeAll(results_fd, "!" +
                             std::string(child_trial ? "trial " + std::to_string(*child_trial)
                                                     : "lead-in of trial " + std::to_string(trials.front())) +
                             ": " + e.what() + "\n");
    if (child_trial) ::_exit(1);
  }
}

}  // namespace

bool BranchedSweepRun::complete() const {
  std::size_t n = 0;
  for (const auto& r : results) n += r ? 1 : 0;
  return n == shard_trials;
}

PushSweepShard parsePushSweepShard(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = split(text, '/');
  unsigned long long i = 0, n = 0;
  if (parts.size() != 2 || !parseUnsigned(parts[0], i) || !parseUnsigned(parts[1], n) || n < 1 || n > 100000 ||
      i >= n) {
    throw std::invalid_argument(flag + " needs i/N with 0 <= i < N <= 100000, got '" + text + "'");
  }
  return PushSweepShard{static_cast<int>(i), static_cast<int>(n)};
}

std::vector<std::vector<std::size_t>> pushTrialGroups(const PushSweepPlan& plan) {
  std::map<std::tuple<int, int, std::uint64_t>, std::size_t> index;
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const PushTrial& t = plan.trials[i];
    const auto key = std::make_tuple(static_cast<int>(t.strategy), static_cast<int>(t.instant), t.seed);
    const auto [it, added] = index.emplace(key, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

std::vector<std::vector<std::size_t>> shardTrialGroups(const PushSweepPlan& plan, const PushSweepShard& shard) {
  validateShard(shard);
  std::vector<std::vector<std::size_t>> all = pushTrialGroups(plan), mine;
  for (std::size_t g = 0; g < all.size(); ++g) {
    if (g % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index)) {
      mine.push_back(std::move(all[g]));
    }
  }
  return mine;
}

std::int64_t branchTick(double push_time, double control_period) {
  auto k = static_cast<std::int64_t>(std::floor(push_time / control_period));
  while (k > 0 && static_cast<double>(k) * control_period > push_time) --k;
  while (static_cast<double>(k + 1) * control_period <= push_time) ++k;
  return k;
}

std::string describePushSweep(const PushSweepPlan& plan) {
  const PushSweep& s = plan.sweep;
  std::string o = "rmpwbc push sweep v1\n";
  auto list = [](const std::vector<double>& v) {
    std::string t;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) t += ',';
      t += exact(v[i]);
    }
    return t;
  };
  o += "forces = " + list(s.forces) + "\n";
  o += "directions = " + list(s.directions_deg) + "\n";
  o += "instants = ";
  for (std::size_t i = 0; i < s.instants.size(); ++i) {
    if (i > 0) o += ',';
    o += toString(s.instants[i]);
  }
  o += "\nstrategies = ";
  for (std::size_t i = 0; i < s.strategies.size(); ++i) {
    if (i > 0) o += ',';
    o += toString(s.strategies[i]);
  }
  o += "\nseeds = " + std::to_string(s.seeds) + "\n";
  // Written only when it is not the default, so that a sweep from seed 1 keeps the plan (and fingerprint) it had
  // before seeds could start elsewhere.
  if (s.first_seed != 1) o += "first_seed = " + std::to_string(s.first_seed) + "\n";
  o += "push_duration = " + exact(s.push_duration) + "\n";
  o += "evaluation_window = " + exact(s.evaluation_window) + "\n";
  o += "cycle_after = " + exact(s.cycle_after) + "\n";
  o += "true_state = " + std::string(s.true_state ? "1" : "0") + "\n";
  // Like first_seed: only when walking, so a stepping-in-place sweep keeps its plan and fingerprint.
  if (s.walk_vx != 0.0) o += "walk_vx = " + exact(s.walk_vx) + "\n";
  o += "config_fnv1a = " + hex(fnv1a(plan.config_text)) + "\n";
  return o;
}

std::string pushSweepFingerprint(const PushSweepPlan& plan) { return hex(fnv1a(describePushSweep(plan))); }

void readPushSweepTrials(const PushSweepPlan& plan, const PushSweepShard& shard, const std::string& folder,
                         BranchedSweepRun& run) {
  const std::string path = (std::filesystem::path(folder) / kTrialsFile).string();
  const std::vector<std::size_t> group_of = groupOfTrial(plan);
  std::ifstream in(path, std::ios::binary);
  if (!in) return;
  std::string line;
  if (!std::getline(in, line)) return;
  if (line != trialsHeader(plan, shard)) {
    throw std::runtime_error(path + " belongs to another sweep or shard ('" + line + "', this one is '" +
                             trialsHeader(plan, shard) + "'): use another --out folder or delete it");
  }
  std::getline(in, line);  // column names
  int line_number = 2;
  while (std::getline(in, line)) {
    ++line_number;
    if (in.eof()) break;  // no newline: a line torn by a kill, dropped (its trial runs again)
    const auto parsed = parseTrialLine(plan, line);
    if (!parsed ||
        group_of[parsed->first] % static_cast<std::size_t>(shard.count) != static_cast<std::size_t>(shard.index)) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": not a trial of this shard: '" + line +
                               "'");
    }
    if (!run.results[parsed->first]) ++run.resumed;
    run.results[parsed->first] = parsed->second;
  }
}

BranchedSweepRun runBranchedPushSweep(const PushSweepPlan& plan, const BranchedSweepOptions& options,
                                      const BranchedSweepProgress& progress) {
  if (options.jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  validateShard(options.shard);
  namespace fs = std::filesystem;
  fs::create_directories(options.folder);
  const std::string trials_path = (fs::path(options.folder) / kTrialsFile).string();

  BranchedSweepRun run;
  run.results.resize(plan.trials.size());
  const std::vector<std::vector<std::size_t>> groups = shardTrialGroups(plan, options.shard);
  for (const auto& g : groups) run.shard_trials += g.size();
  readPushSweepTrials(plan, options.shard, options.folder, run);
  writeWholeFile((fs::path(options.folder) / kPlanFile).string(),
                 describePushSweep(plan) + "shard = " + shardText(options.shard) + "\n");
  writeWholeFile((fs::path(options.folder) / kConfigFile).string(), plan.config_text);

  // Rewrite trials.csv with what was read (drops a torn last line), then append.
  {
    std::string text = trialsHeader(plan, options.shard) + "\ntrial," + pushSweepCsvHeader() + "\n";
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      if (run.results[i]) text += std::to_string(i) + "," + pushSweepCsvRow(*run.results[i]) + "\n";
    }
    writeWholeFile(trials_path, text);
  }
  std::vector<std::vector<std::size_t>> work;
  for (const auto& g : groups) {
    std::vector<std::size_t> left;
    for (std::size_t i : g) {
      if (!run.results[i]) left.push_back(i);
    }
    if (!left.empty()) work.push_back(std::move(left));
  }
  const std::size_t to_do = run.shard_trials - run.resumed;
  if (work.empty()) return run;

  const int file_fd = ::open(trials_path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (file_fd < 0) throw std::runtime_error("cannot open '" + trials_path + "' for appending");
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) {
    ::close(file_fd);
    throw std::runtime_error("pipe failed");
  }
  // Which group and trial comes next, shared by the worker processes.
  std::vector<std::size_t> group_sizes;
  for (const auto& g : work) group_sizes.push_back(g.size());
  std::optional<BranchWorkQueue> queue;
  try {
    queue.emplace(std::move(group_sizes));
  } catch (const std::exception&) {
    ::close(file_fd);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw;
  }

  // More workers than groups is fine: the extra ones join groups (one worker per trial at most).
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(options.jobs), to_do));
  std::vector<pid_t> pids;
  std::fflush(nullptr);
  for (int w = 0; w < workers; ++w) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed sweep leaves no worker running
      ::close(pipe_fds[0]);
      ::close(file_fd);
      for (;;) {
        const std::size_t g = queue->nextGroup();
        if (g >= work.size()) break;
        runGroupInWorker(plan, work[g], g, *queue, pipe_fds[1]);
      }
      std::fflush(nullptr);
      ::_exit(0);
    }
    if (pid > 0) pids.push_back(pid);
  }
  ::close(pipe_fds[1]);

  std::string failure = pids.empty() ? "could not start a worker process" : "";
  std::string pending;
  std::size_t done = 0;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buffer, static_cast<std::size_t>(n));
    std::string::size_type end;
    while ((end = pending.find('\n')) != std::string::npos) {
      const std::string line = pending.substr(0, end);
      pending.erase(0, end + 1);
      if (!line.empty() && line[0] == '!') {
        if (failure.empty()) failure = line.substr(1);
        for (pid_t pid : pids) ::kill(pid, SIGTERM);  // our own workers, by id
        continue;
      }
      const auto parsed = parseTrialLine(plan, line);
      if (!parsed) {
        if (failure.empty()) failure = "a worker sent a malformed row: '" + line + "'";
        continue;
      }
      writeAll(file_fd, line + "\n");
      run.results[parsed->first] = parsed->second;
      ++done;
      if (progress) progress(done, to_do);
    }
  }
  ::close(pipe_fds[0]);
  ::close(file_fd);
  for (pid_t pid : pids) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (failure.empty() && (!WIFEXITED(status) || WEXITSTATUS(status) != 0)) {
      failure = "a worker process ended abnormally (status " + std::to_string(status) + ")";
    }
  }
  if (!failure.empty())
    throw std::runtime_error("sweep stopped: " + failure + " (finished trials kept in " + trials_path +
                             "; run the same command again to continue)");
  return run;
}

PushSweepPlan readPushSweepPlan(const std::string& folder, PushSweepShard* shard) {
  namespace fs = std::filesystem;
  const std::string path = (fs::path(folder) / kPlanFile).string();
  const std::string text = readWholeFile(path);
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  if (line != "rmpwbc push sweep v1") throw std::runtime_error(path + ": not a push sweep plan");
  while (std::getline(lines, line)) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) throw std::runtime_error(path + ": malformed line '" + line + "'");
    values[line.substr(0, eq)] = line.substr(eq + 3);
  }
  auto get = [&](const std::string& key) {
    const auto it = values.find(key);
    if (it == values.end()) throw std::runtime_error(path + ": no '" + key + "'");
    return it->second;
  };
  auto numbers = [&](const std::string& key) {
    std::vector<double> v;
    for (const std::string& p : split(get(key), ',')) {
      double x = 0.0;
      if (!parseDouble(p, x)) throw std::runtime_error(path + ": bad number '" + p + "' in " + key);
      v.push_back(x);
    }
    return v;
  };
  auto number = [&](const std::string& key) {
    double x = 0.0;
    if (!parseDouble(get(key), x)) throw std::runtime_error(path + ": bad " + key);
    return x;
  };
  try {
    PushSweep s;
    s.forces = numbers("forces");
    s.directions_deg = numbers("directions");
    s.instants = parsePushInstants(path, get("instants"));
    s.strategies = parsePushStrategies(path, get("strategies"));
    s.seeds = parseCount(path + " seeds", get("seeds"), 100000);
    if (text.find("\nfirst_seed = ") != std::string::npos) {
      s.first_seed = static_cast<std::uint64_t>(parseCount(path + " first_seed", get("first_seed"), 1000000000));
    }
    s.push_duration = number("push_duration");
    s.evaluation_window = number("evaluation_window");
    s.cycle_after = number("cycle_after");
    s.true_state = get("true_state") == "1";
    if (text.find("\nwalk_vx = ") != std::string::npos) s.walk_vx = number("walk_vx");
    s.config_path = (fs::path(folder) / kConfigFile).string();
    PushSweepPlan plan = planPushSweep(s);
    if (describePushSweep(plan) + "shard = " + get("shard") + "\n" != text) {
      throw std::runtime_error(path + ": does not match its " + kConfigFile + " (edited?)");
    }
    if (shard) *shard = parsePushSweepShard(path + " shard", get("shard"));
    return plan;
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::vector<PushTrialResult> mergePushSweepShards(const std::vector<std::string>& folders, PushSweepPlan& plan) {
  if (folders.empty()) throw std::runtime_error("merge: no shard folders given");
  PushSweepShard first_shard;
  plan = readPushSweepPlan(folders.front(), &first_shard);
  const std::string fingerprint = pushSweepFingerprint(plan);
  BranchedSweepRun run;
  run.results.resize(plan.trials.size());
  std::vector<bool> seen(static_cast<std::size_t>(first_shard.count), false);
  for (const std::string& folder : folders) {
    PushSweepShard shard;
    const PushSweepPlan p = readPushSweepPlan(folder, &shard);
    if (pushSweepFingerprint(p) != fingerprint) {
      throw std::runtime_error("merge: " + folder + " holds another sweep than " + folders.front());
    }
    if (shard.count != first_shard.count) {
      throw std::runtime_error("merge: " + folder + " is shard " + shardText(shard) + ", " + folders.front() +
                               " is of " + std::to_string(first_shard.count));
    }
    if (seen[static_cast<std::size_t>(shard.index)]) {
      throw std::runtime_error("merge: shard " + shardText(shard) + " given twice (" + folder + ")");
    }
    seen[static_cast<std::size_t>(shard.index)] = true;
    readPushSweepTrials(plan, shard, folder, run);
  }
  for (std::size_t s = 0; s < seen.size(); ++s) {
    if (!seen[s]) {
      throw std::runtime_error("merge: shard " + std::to_string(s) + "/" + std::to_string(seen.size()) + " is missing");
    }
  }
  std::vector<PushTrialResult> results;
  results.reserve(plan.trials.size());
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    if (!run.results[i]) {
      throw std::runtime_error("merge: trial " + std::to_string(i) + " is missing (shard " +
                               std::to_string(groupOfTrial(plan)[i] % seen.size()) + " not finished?)");
    }
    results.push_back(*run.results[i]);
  }
  return results;
}

}  // namespace rmpwbc::sim
