// pat-sim's subcommands, one function each (pat_sim_<name>_command.cpp); pat_sim_main.cpp lists them.
#pragma once

#include <string>

#include "sim_host/app/pat_locomotion_scenarios.hpp"
#include "sim_host/app/pat_sim_cli.hpp"

namespace rmpwbc::sim::cli {

Command addStepCommand(CLI::App& root);
Command addPushCommand(CLI::App& root);
Command addStandCommand(CLI::App& root);
Command addSweepCommand(CLI::App& root);
Command addFaultsCommand(CLI::App& root);
Command addHilCommand(CLI::App& root);
Command addSweepMergeCommand(CLI::App& root);
Command addViewCommand(CLI::App& root);

// Shared by step and push (pat_sim_locomotion_command.cpp).
struct LocomotionCommandOptions {
  LocomotionScenarioOptions scenario;
  std::string out;
  std::string log;  // MCAP run log (pat_run_log.hpp)
};
// --duration, --seed, --config, --true-state, --out, --log.
void addLocomotionOptions(CLI::App& app, LocomotionCommandOptions& options);
// Checks --out, runs the scenario, prints its summary; 0 recovered, 1 fell/stopped/collided.
int runLocomotionCommand(const LocomotionCommandOptions& options);

}  // namespace rmpwbc::sim::cli
