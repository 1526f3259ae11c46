// The command-line framework of pat-sim: one CLI11 subcommand per scenario, each added by one function in its own
// file (<name>_command.cpp, declared in commands.hpp), so a new scenario is one new file and one
// line in main.cpp.
//
// Why this strictness: every option belongs to the scenarios that use it (an option a scenario ignores is an error
// naming the scenario), numbers are decimal and finite and checked against their range (no hex, no wrap-around),
// options that only make sense together are checked together, and the output folder is checked before any
// simulation runs. Exit codes: 0 ran (or --help), 1 the robot fell or collided (scenarios), 2 usage or bad input.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rmpwbc::sim::cli {

// A command line that parsed but does not make sense (inconsistent options): exit 2 with the message.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One subcommand: its CLI11 node and what runs when it was chosen (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using CommandFactory = Command (*)(CLI::App& root);

// A subcommand whose arguments (--help included) all go to a tool's own strict parser, `main(argc, argv)`-style,
// as "pat-sim <name> <args...>".
Command addForwardingCommand(CLI::App& root, const std::string& name, const std::string& description,
                             int (*run)(int argc, char** argv));

// A real number option: decimal, finite, in [min, max] (else a usage error naming the option and the range).
CLI::Option* addReal(CLI::App& app, const std::string& name, double& target, const std::string& help, double min,
                     double max);
// An integer option: decimal, in [min, max], no wrap-around.
CLI::Option* addInteger(CLI::App& app, const std::string& name, long long& target, const std::string& help,
                        long long min, long long max);
// --seed: an unsigned 64-bit decimal integer.
CLI::Option* addSeed(CLI::App& app, std::uint64_t& target);
// A word from a fixed list.
CLI::Option* addChoice(CLI::App& app, const std::string& name, std::string& target, const std::string& help,
                       const std::vector<std::string>& choices);

// Creates `folder` (and parents) and proves it writable by creating and removing a probe file, so a bad --out
// fails before the simulation, not after it. Throws UsageError.
void prepareOutputFolder(const std::string& folder);

// A push that would start or end after the run is a push that never happens (or is cut short): UsageError.
void checkPushWithinRun(double push_start, double push_duration, double run_duration);

// Parses argv into one of the commands and runs it. Help: exit 0; usage errors: message on stderr, exit 2.
int runCommandLine(const std::string& program, const std::string& description,
                   const std::vector<CommandFactory>& factories, int argc, char** argv);

}  // namespace rmpwbc::sim::cli
