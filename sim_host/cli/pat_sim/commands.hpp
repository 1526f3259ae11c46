// pat-sim's subcommands, one function each (<name>_command.cpp); main.cpp lists them.
#pragma once

#include <string>

#include "sim_host/scenarios/pat_locomotion_scenario.hpp"
#include "sim_host/cli/pat_sim/cli_options.hpp"
#include "sim_host/cli/pat_sim/live_view.hpp"

namespace rmpwbc::sim::cli {

Command addStepCommand(CLI::App& root);
Command addWalkCommand(CLI::App& root);
Command addPushCommand(CLI::App& root);
Command addStandCommand(CLI::App& root);
Command addSweepCommand(CLI::App& root);
Command addFaultsCommand(CLI::App& root);
Command addHilCommand(CLI::App& root);
Command addSweepMergeCommand(CLI::App& root);
Command addViewCommand(CLI::App& root);

// Shared by step and push (locomotion_options.cpp).
struct LocomotionCommandOptions {
  LocomotionScenarioOptions scenario;
  std::string out;
  std::string log;  // MCAP run log (pat_run_log.hpp)
  bool print_steps = false;  // --steps (pat_step_report.hpp)
  LiveViewOptions live;      // --live (live_view.hpp)
};
// --duration, --seed, --config, --true-state, --out, --log, --steps, --live and its --live-* options.
void addLocomotionOptions(CLI::App& app, LocomotionCommandOptions& options);
// Checks --out, runs the scenario, prints its summary; 0 recovered, 1 fell/stopped/collided.
int runLocomotionCommand(const LocomotionCommandOptions& options);

}  // namespace rmpwbc::sim::cli
