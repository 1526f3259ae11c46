// pat-sim hil: serves the ODE world to a separate pat-firmware process in lockstep. Its options are parsed by
// runHilCommand's own strict parser (sim_host/hil/pat_hil_command.cpp); this subcommand only forwards them.
#include <string>
#include <vector>

#include "sim_host/cli/pat_sim/commands.hpp"
#include "sim_host/hil/pat_hil_server.hpp"

namespace rmpwbc::sim::cli {

Command addHilCommand(CLI::App& root) {
  return addForwardingCommand(root, "hil",
                              "serve the world to a separate pat-firmware process in lockstep (options: pat-sim hil --help)",
                              runHilCommand);
}

}  // namespace rmpwbc::sim::cli
