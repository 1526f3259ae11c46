// pat-sim's command line as a user types it (issue 18): each input that used to be silently misread, ignored or
// hang is now an error with a clear message and exit code 2, and the valid forms still run. Runs the built tool.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>

#include "test/support/run_command.hpp"

namespace {

using rmpwbc::test::CommandResult;
using rmpwbc::test::runCommand;

CommandResult patSim(const std::string& args, int timeout = 60) { return runCommand(RMPWBC_PAT_SIM " " + args, timeout); }

struct UsageCase {
  const char* args;
  const char* message;  // must appear in the output
};

class PatSimUsage : public ::testing::TestWithParam<UsageCase> {};

TEST_P(PatSimUsage, IsAnErrorWithExit2AndAClearMessage) {
  const UsageCase c = GetParam();
  const CommandResult r = patSim(c.args, 30);
  EXPECT_FALSE(r.signalled) << r.output;
  EXPECT_EQ(r.exit_code, 2) << "pat-sim " << c.args << "\n" << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << "pat-sim " << c.args << "\n" << r.output;
  // Usage errors are found before any simulation: nothing is printed as a result.
  EXPECT_EQ(r.output.find("simulated"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    WhyCases, PatSimUsage,
    ::testing::Values(
        // Options a scenario does not use (used to be accepted and ignored).
        UsageCase{"step --push-force 1000", "pat-sim step: --push-force: not an option of the step scenario"},
        UsageCase{"step --height 0.4", "--height: not an option of the step scenario"},
        UsageCase{"step --actuation direct", "--actuation: not an option of the step scenario"},
        UsageCase{"step --no-balance", "--no-balance: not an option of the step scenario"},
        UsageCase{"step --strategy baseline", "--strategy: not an option of the step scenario"},
        UsageCase{"stand --config x.cfg", "pat-sim stand: --config: not an option of the stand scenario"},
        UsageCase{"stand --strategy proposed", "--strategy: not an option of the stand scenario"},
        UsageCase{"stand --true-state", "--true-state: not an option of the stand scenario"},
        UsageCase{"sweep --push-force 10", "--push-force: not an option of the sweep scenario"},
        // Pushes that would never happen (or be cut short).
        UsageCase{"push --push-force 100 --push-start 5 --duration 3",
                  "the push starts at 5 s, not before the run ends (--duration 3 s)"},
        UsageCase{"push --push-force 100 --push-start 2.99 --duration 3", "the push ends at 3.01 s, after the run ends"},
        UsageCase{"push --push-force 100 --duration 1", "the push starts at 2.462 s, not before the run ends"},
        // The default push instant is the configuration's T2, not a constant: the 0.4 s gait's first swing of the
        // cycle starting at 2.1 s is centred 0.01 s dual support + 0.39 s / 2 later.
        UsageCase{"push --push-force 100 --duration 1 --config " RMPWBC_SOURCE_DIR "/sim_host/config/pat-0.4s-gait.cfg",
                  "the push starts at 2.205 s, not before the run ends"},
        UsageCase{"push --push-force 0", "--push-force 0 is no push"},
        UsageCase{"push", "--push-force is required"},
        UsageCase{"stand --push-force 20 --duration 2", "the push starts at 3 s, not before the run ends"},
        UsageCase{"stand --push-start 1", "--push-start without a non-zero --push-force has no effect"},
        // Numbers: no wrap-around, no hex, no junk, ranges.
        UsageCase{"step --seed 99999999999999999999999", "--seed: '99999999999999999999999' is out of range"},
        UsageCase{"step --seed -1", "--seed: '-1' is not an integer"},
        UsageCase{"step --duration 0x10", "--duration: '0x10' is not a finite number"},
        UsageCase{"step --duration 1e400", "--duration: '1e400' is not a finite number"},
        UsageCase{"step --duration nan", "--duration: 'nan' is not a finite number"},
        UsageCase{"step --duration 10s", "--duration: '10s' is not a finite number"},
        UsageCase{"step --duration 0", "--duration: 0 is outside [0.002, 3600]"},
        UsageCase{"step --duration 1 --duration 2", "--duration"},
        UsageCase{"stand --height 0.9", "--height: 0.9 is outside [0.3, 0.5]"},
        UsageCase{"sweep --seeds 0x10", "--seeds: '0x10' is not an integer"},
        UsageCase{"sweep --threads 99999999999999999999", "--threads"},
        UsageCase{"sweep --forces 0x10", "--forces: '0x10' in '0x10' is not a finite number"},
        UsageCase{"push --push-force 100 --strategy fastest", "--strategy"},
        // Output folders checked before the run (used to fail after the whole simulation).
        UsageCase{"step --duration 1 --out /proc/x", "--out /proc/x: cannot create the folder"},
        UsageCase{"stand --duration 1 --out /proc/x", "--out /proc/x: cannot create the folder"},
        UsageCase{"sweep --forces 10 --directions 0 --instants T1 --strategies baseline --out /proc/x",
                  "--out /proc/x: cannot create the folder"},
        UsageCase{"step --out /dev/null", "--out /dev/null: exists and is not a folder"},
        // Run logs and the replay server (issue 17).
        UsageCase{"step --duration 1 --log /proc/x.mcap", "--log: mcap /proc/x.mcap:"},
        UsageCase{"stand --log x.mcap", "--log"},
        UsageCase{"view", "run is required"},
        UsageCase{"view /dev/null", "/dev/null: not an MCAP file"},
        UsageCase{"view /nonexistent.mcap", "/nonexistent.mcap: not an MCAP file"},
        UsageCase{"view " RMPWBC_SOURCE_DIR "/README.md --port 70000", "--port: 70000 is outside [0, 65535]"},
        // Configuration files that are not configuration files (used to run on defaults, or hang on /dev/zero).
        UsageCase{"step --config /tmp", "/tmp: is a directory, not a configuration file"},
        UsageCase{"step --config /dev/null", "/dev/null: is not a regular file"},
        UsageCase{"step --config /dev/zero", "/dev/zero: is not a regular file"},
        UsageCase{"sweep --config /dev/zero", "/dev/zero: is not a regular file"},
        UsageCase{"step --config /nonexistent.cfg", "/nonexistent.cfg: cannot open configuration file"},
        // Scenario selection.
        UsageCase{"", "A subcommand is required"},
        UsageCase{"run", "unknown scenario 'run' (available: step, walk, push, stand, hil, sweep"},
        // Walking commands.
        UsageCase{"walk --vx abc", "--vx: 'abc' is not a finite number"},
        UsageCase{"walk --yaw-rate nan", "--yaw-rate: 'nan' is not a finite number"},
        UsageCase{"walk --vx 0.1 --profile x.csv", "--vx excludes --profile"},
        UsageCase{"walk --profile /nonexistent/course.csv", "--profile: /nonexistent/course.csv: cannot be read"},
        UsageCase{"--seed 3 step", "--seed"}),
    [](const ::testing::TestParamInfo<UsageCase>& param_info) {
      std::string name = std::to_string(param_info.index) + "_";
      for (const char* c = param_info.param.args; *c != '\0' && name.size() < 48; ++c) {
        name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
      }
      return name;
    });

std::string patConfigWith(const std::string& name, const std::string& drop_key, const std::string& replace_line = "") {
  std::ifstream in(RMPWBC_SOURCE_DIR "/sim_host/config/pat.cfg");
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line.substr(1, line.find(']') - 1);
    const std::string key = line.substr(0, line.find_first_of(" =")).c_str();
    if (!drop_key.empty() && section + "." + key == drop_key) {
      if (!replace_line.empty()) out << replace_line << "\n";
      continue;
    }
    out << line << "\n";
  }
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << out.str();
  return path;
}

// A configuration missing one key used to take the default silently (gait.period's makes Pat fall).
TEST(PatSimConfig, AMissingKeyIsRefusedNamingItAndItsDefault) {
  const std::string path = patConfigWith("no_period.cfg", "gait.period");
  const CommandResult r = patSim("step --duration 1 --config " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("1 key(s) missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gait.period (the default would be 0.6)"), std::string::npos) << r.output;
}

// body.height 0.9 m is beyond Pat's straight leg (0.507 m): refused, not flown into a fall.
TEST(PatSimConfig, ABodyHeightPatCannotReachIsRefused) {
  const std::string path = patConfigWith("tall.cfg", "body.height", "height = 0.9");
  const CommandResult r = patSim("step --duration 1 --config " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(": body.height: 0.9 is outside the allowed range [0.3, 0.48]"), std::string::npos) << r.output;
}

TEST(PatSimConfig, AnEmptyFileIsRefused) {
  const std::string path = ::testing::TempDir() + "empty_pat.cfg";
  std::ofstream(path) << "# only a comment\n";
  const CommandResult r = patSim("step --config " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the file is empty"), std::string::npos) << r.output;
}

// The shipped configuration is complete: it runs, and a short valid run prints its summary.
TEST(PatSimRuns, TheShippedConfigurationIsCompleteAndRuns) {
  const CommandResult r = patSim("step --duration 1 --seed 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("step: recovered after 1.000 s simulated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max |base height - command| 0.0"), std::string::npos) << r.output;
}

// A figure that was not measured is not printed as 0.000 (it used to be, e.g. after an early fall).
TEST(PatSimRuns, AnUnmeasuredFigureIsSaidToBeUnmeasured) {
  const std::string out = ::testing::TempDir() + "short_step";
  const CommandResult r = patSim("step --duration 0.4 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not measured"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("max |base height - command| 0.000"), std::string::npos) << r.output;
  std::ifstream json(out + "/step.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"max_height_error_m\": null"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"tracking_ticks\": 0"), std::string::npos) << text.str();
}

// Each scenario has its own help, listing its options only.
TEST(PatSimRuns, PerScenarioHelp) {
  const CommandResult step = patSim("step --help");
  EXPECT_EQ(step.exit_code, 0);
  EXPECT_NE(step.output.find("--true-state"), std::string::npos) << step.output;
  EXPECT_EQ(step.output.find("--push-force"), std::string::npos) << step.output;
  const CommandResult stand = patSim("stand --help");
  EXPECT_NE(stand.output.find("--actuation"), std::string::npos) << stand.output;
  EXPECT_EQ(stand.output.find("--config"), std::string::npos) << stand.output;
  const CommandResult root = patSim("--help");
  for (const char* s : {"step", "push", "stand", "sweep"}) EXPECT_NE(root.output.find(s), std::string::npos);
}

}  // namespace
