// pat-sim hil: serves the ODE world to a separate pat-firmware process in lockstep. Its options are parsed by
// runHilCommand's own strict parser (sim_host/hil/pat_hil_command.cpp); this subcommand only forwards them.
#include <string>
#include <vector>

#include "sim_host/app/pat_sim_commands.hpp"
#include "sim_host/hil/pat_hil_server.hpp"

namespace rmpwbc::sim::cli {

Command addHilCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "hil", "serve the world to a separate pat-firmware process in lockstep (options: pat-sim hil --help)");
  app->prefix_command();  // every argument goes to runHilCommand, --help included
  app->set_help_flag();
  return {app, [app] {
            std::vector<std::string> args = {"pat-sim", "hil"};
            for (const std::string& a : app->remaining()) args.push_back(a);
            std::vector<char*> argv;
            for (std::string& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            return runHilCommand(static_cast<int>(args.size()), argv.data());
          }};
}

}  // namespace rmpwbc::sim::cli
