// pat-sim: run Pat's simulation scenarios from the command line. See pat-sim --help and pat-sim <scenario> --help.
// Each scenario is one subcommand added by one function in its own file (commands.hpp); add it here.
#include "sim_host/cli/pat_sim/commands.hpp"

int main(int argc, char** argv) {
  using namespace rmpwbc::sim::cli;
  return runCommandLine("pat-sim", "Pat's simulation scenarios (ODE world, emulated MIT-mode motors, the firmware's "
                                   "controller)",
                        {addStepCommand, addWalkCommand, addPushCommand, addStandCommand, addHilCommand, addSweepCommand, addSweepMergeCommand,
                         addFaultsCommand, addViewCommand}, argc, argv);
}
