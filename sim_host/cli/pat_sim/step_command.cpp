// pat-sim step: Pat steps in place under the full controller.
#include <memory>

#include "sim_host/cli/pat_sim/commands.hpp"

namespace rmpwbc::sim::cli {

Command addStepCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "step", "Pat steps in place under the full controller (estimator, gait, TVR, MPC, WBC with RMPs, WBIC) through "
              "the HAL motor bus and the emulated MIT-mode motors");
  auto options = std::make_shared<LocomotionCommandOptions>();
  options->scenario.scenario = "step";
  addLocomotionOptions(*app, *options);
  return {app, [options] { return runLocomotionCommand(*options); }};
}

}  // namespace rmpwbc::sim::cli
