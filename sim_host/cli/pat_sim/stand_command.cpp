// pat-sim stand: Pat holds a standing equilibrium (placeholder joint-PD + LQR balance controller).
#include <cstdio>
#include <memory>

#include "sim_host/scenarios/pat_stand_scenario.hpp"
#include "sim_host/cli/pat_sim/commands.hpp"

namespace rmpwbc::sim::cli {
namespace {

struct StandCommandOptions {
  StandScenarioOptions scenario;
  std::string actuation = "mit-can";
  std::string out;
  bool no_balance = false;
};

int runStand(const CLI::App& app, StandCommandOptions& options) {
  StandScenarioOptions& o = options.scenario;
  o.actuation = options.actuation == "direct" ? PatActuation::kDirect : PatActuation::kMitCan;
  o.balance = !options.no_balance;
  if (o.push_force == 0.0) {
    for (const char* flag : {"--push-direction", "--push-start", "--push-duration"}) {
      if (app.count(flag) > 0) throw UsageError(std::string(flag) + " without a non-zero --push-force has no effect");
    }
  } else {
    checkPushWithinRun(o.push_start, o.push_duration, o.duration);
  }
  if (!options.out.empty()) prepareOutputFolder(options.out);
  const StandScenarioResult r = runStandScenario(o);
  if (!options.out.empty()) writeStandOutputs(o, r, options.out);
  std::printf("stand: %s after %.3f s simulated (%.2f s wall, real-time factor %.1f)\n", r.fallen ? "FELL" : "standing",
              r.simulated_time, r.wall_time, r.real_time_factor);
  if (r.fallen) std::printf("  fell at %.3f s\n", r.fall_time);
  std::printf("  base height: final %.4f m, max |error| %.4f m (command %.3f m), min %.4f m\n", r.final_base_height,
              r.max_height_error, o.base_height, r.min_base_height);
  std::printf("  max lateral excursion %.4f m; self-collisions %llu (min capsule clearance %.4f m)\n",
              r.max_lateral_excursion, static_cast<unsigned long long>(r.self_collisions), r.min_capsule_clearance);
  if (!options.out.empty()) std::printf("  wrote %s/stand.{csv,json,svg}\n", options.out.c_str());
  return r.fallen ? 1 : 0;
}

}  // namespace

Command addStandCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "stand", "Pat holds a standing equilibrium (placeholder joint-PD + LQR balance controller), optionally pushed");
  auto options = std::make_shared<StandCommandOptions>();
  StandScenarioOptions& s = options->scenario;
  addReal(*app, "--duration", s.duration, "simulated time in s (default 10)", 0.002, 3600.0);
  addSeed(*app, s.seed);
  addReal(*app, "--push-force", s.push_force, "push on the base centre of mass in N (default 0: none)", -1e4, 1e4);
  addReal(*app, "--push-direction", s.push_direction_deg, "deg, 0 = forward (+x), 90 = left (+y) (default 90)", -360.0,
          360.0);
  addReal(*app, "--push-start", s.push_start, "s (default 3)", 0.0, 3600.0);
  addReal(*app, "--push-duration", s.push_duration, "s (default 0.02)", 0.001, 10.0);
  addReal(*app, "--height", s.base_height, "commanded base height in m (default 0.45)", 0.3, 0.5);
  addChoice(*app, "--actuation", options->actuation,
            "mit-can: motors on the in-process CAN bus (default); direct: the direct-torque path", {"mit-can", "direct"});
  app->add_flag("--no-balance", options->no_balance, "pure joint PD (demonstrates that it topples)");
  app->add_option("--out", options->out, "write stand.csv, .json, .svg into this folder")->type_name("FOLDER");
  return {app, [app, options] { return runStand(*app, *options); }};
}

}  // namespace rmpwbc::sim::cli
