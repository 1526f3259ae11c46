// pat-sim faults: injects each fault class into Pat's closed loop and prints the fault table (docs/faults-and-bad-input.md).
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include "sim_host/experiments/faults/pat_fault_injection.hpp"
#include "sim_host/cli/pat_sim/commands.hpp"

namespace rmpwbc::sim::cli {
namespace {

struct FaultsCommandOptions {
  FaultRunOptions run;
  std::vector<std::string> only;
  std::string markdown;
};

int runFaults(const FaultsCommandOptions& o) {
  std::vector<FaultClassInfo> chosen;
  for (const std::string& name : o.only) {
    try {
      chosen.push_back(faultClassByName(name));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  if (chosen.empty()) chosen = faultClasses();
  std::vector<FaultRunResult> results;
  for (const FaultClassInfo& info : chosen) {
    std::fprintf(stderr, "faults: %s ...\n", info.name);
    results.push_back(runFaultScenario(info.fault, o.run));
  }
  const std::string table = formatFaultTable(results, o.run);
  std::fputs(table.c_str(), stdout);
  if (!o.markdown.empty()) {
    std::ofstream out(o.markdown, std::ios::trunc);
    if (!(out << table) || !out.flush()) throw std::runtime_error(o.markdown + ": cannot write");
  }
  int failed = 0;
  for (const FaultRunResult& r : results) failed += r.asDefined() ? 0 : 1;
  std::printf("\n%zu fault classes, %d not as defined\n", results.size(), failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command addFaultsCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "faults", "injects each fault class (motors, bus, IMU, mocap, NaN, estimator, joint limits, torque saturation) "
                "while Pat steps in place and prints the fault table (detection time, reaction, outcome); exit 0 when "
                "every class got its defined reaction, 1 otherwise");
  auto o = std::make_shared<FaultsCommandOptions>();
  addSeed(*app, o->run.seed);
  addReal(*app, "--inject-at", o->run.inject_at,
          "s of stepping before the fault starts (default: a quarter into the second left swing of the gait schedule, "
          "2.1 s with pat.cfg; the rows' expected reactions are defined for the left swing)",
          0.5, 60.0);
  addReal(*app, "--observe", o->run.observe_for, "s observed after the fault starts (default 3)", 0.1, 60.0);
  app->add_option("--fault", o->only, "only these fault classes (repeatable; default all)")->type_name("NAME");
  app->add_option("--markdown", o->markdown, "also write the table to this file")->type_name("FILE");
  return {app, [o] { return runFaults(*o); }};
}

}  // namespace rmpwbc::sim::cli
