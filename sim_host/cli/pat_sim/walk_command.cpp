// pat-sim walk: Pat walks at a commanded body-frame velocity (constant, or a scripted course from a CSV profile).
#include <memory>
#include <stdexcept>
#include <string>

#include "sim_host/cli/pat_sim/commands.hpp"
#include "sim_host/scenarios/walk_profile.hpp"

namespace rmpwbc::sim::cli {

Command addWalkCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "walk", "Pat walks at a commanded velocity (forward, sideways, turning) under the full controller; prints the "
              "velocity tracking per gait cycle");
  auto options = std::make_shared<LocomotionCommandOptions>();
  auto command = std::make_shared<WalkSetpoint>();
  auto profile = std::make_shared<std::string>();
  options->scenario.scenario = "walk";
  addLocomotionOptions(*app, *options);
  CLI::Option* vx = addReal(*app, "--vx", command->vx, "forward velocity in m/s (default 0)", -10.0, 10.0);
  CLI::Option* vy = addReal(*app, "--vy", command->vy, "sideways velocity in m/s, + left (default 0)", -10.0, 10.0);
  CLI::Option* wz =
      addReal(*app, "--yaw-rate", command->yaw_rate, "turning rate in rad/s, + left (default 0)", -20.0, 20.0);
  CLI::Option* file = app->add_option("--profile", *profile,
                                      "a course: CSV with the header time_s,vx_mps,vy_mps,yaw_rate_radps; each row's "
                                      "command holds from its time on")
                          ->type_name("FILE.csv");
  file->excludes(vx)->excludes(vy)->excludes(wz);
  return {app, [options, command, profile] {
            LocomotionScenarioOptions& o = options->scenario;
            if (!profile->empty()) {
              try {
                o.walk_profile = readWalkProfile(*profile);
              } catch (const std::runtime_error& e) {
                throw UsageError(std::string("--profile: ") + e.what());
              }
            } else {
              o.walk_profile = {WalkSetpoint{0.0, command->vx, command->vy, command->yaw_rate}};
            }
            return runLocomotionCommand(*options);
          }};
}

}  // namespace rmpwbc::sim::cli
