// What pat-sim step and push share: their common options and the run with its printed summary.
#include <cmath>
#include <cstdio>
#include <memory>

#include "sim_host/scenarios/pat_run_log.hpp"

#include "sim_host/cli/pat_sim/commands.hpp"

namespace rmpwbc::sim::cli {

void addLocomotionOptions(CLI::App& app, LocomotionCommandOptions& o) {
  addReal(app, "--duration", o.scenario.duration, "simulated time in s (default 10)", 0.002, 3600.0);
  addSeed(app, o.scenario.seed);
  app.add_option("--config", o.scenario.config_path,
                 "controller configuration (default: the source tree's sim_host/config/pat.cfg)")
      ->type_name("FILE");
  app.add_flag("--true-state", o.scenario.true_state,
               "feed the controller the simulator's true state instead of the estimate");
  app.add_option("--out", o.out, "write <scenario>.csv, .json, .svg and <scenario>_feet.svg into this folder")
      ->type_name("FOLDER");
  app.add_option("--log", o.log,
                 "write the run as an MCAP log for Foxglove and the replay page (pat-sim view): transforms, joint "
                 "states, sensors, estimate vs truth, controller status, 3D scene")
      ->type_name("FILE.mcap");
  app.add_flag("--steps", o.print_steps,
               "print one line per step (plans, footholds, capture point, margins; push runs: from the step before "
               "the push); --out also writes them as steps.csv");
  addLiveViewOptions(app, o.live);
}

int runLocomotionCommand(const LocomotionCommandOptions& options) {
  const LocomotionScenarioOptions& lo = options.scenario;
  if (!options.out.empty()) prepareOutputFolder(options.out);
  // The log is opened before the run, so a bad --log fails before the simulation, not after it.
  std::unique_ptr<PatRunLog> log;
  if (!options.log.empty()) {
    try {
      log = std::make_unique<PatRunLog>(options.log, PatRunLogSettings{});
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--log: ") + e.what());
    }
  }
  // Listening before the run too: a port in use fails before the simulation.
  std::unique_ptr<LiveView> live;
  if (!options.live.listen.empty()) live = std::make_unique<LiveView>(options.live);
  LocomotionScenarioOptions run_options = lo;
  run_options.record_steps = options.print_steps || !options.out.empty();
  // Encoded tick by tick as the run goes: a long run needs no memory per tick for its log.
  if (log || live) {
    run_options.on_frame = [&log, &live](const PatRunFrame& f) {
      if (log) log->record(f);
      if (live) live->frame(f);
    };
  }
  const LocomotionScenarioResult r = runLocomotionScenario(run_options);
  if (live) live->stop();
  if (!options.out.empty()) {
    writeLocomotionOutputs(lo, r, options.out);
    writeStepReportCsv(r.steps, options.out + "/steps.csv");
  }
  if (log) log->close();
  const bool push = lo.scenario == "push";
  std::printf("%s%s%s: %s after %.3f s simulated (%.2f s wall, real-time factor %.1f), %s state\n",
              lo.scenario.c_str(), push ? " " : "", push ? toString(lo.strategy) : "",
              r.success() ? "recovered" : (r.fallen || r.safety_stop) ? "FAILED" : "collided", r.simulated_time,
              r.wall_time, r.real_time_factor, lo.true_state ? "true" : "estimated");
  if (push) {
    std::printf("  push %.1f N at %.1f deg for %.3f s from t = %.3f s\n", lo.push_force, lo.push_direction_deg,
                lo.push_duration, lo.push_start);
  }
  if (r.fallen) std::printf("  fell (base below 0.25 m) at %.3f s\n", r.fall_time);
  if (r.safety_stop) std::printf("  safety stop at %.3f s: %s\n", r.safety_time, r.safety_reason.c_str());
  if (!lo.walk_profile.empty()) {
    std::printf("  velocity tracking over %d gait cycles (2 s after each command): error RMS %.3f m/s (max %.3f), "
                "yaw rate %.3f rad/s (max %.3f)\n",
                r.tracking.counted, r.tracking.linear_rms, r.tracking.max_linear_error, r.tracking.yaw_rate_rms,
                r.tracking.max_yaw_rate_error);
    std::printf("  per axis of the heading frame: forward error RMS %.3f m/s (mean %+.3f), lateral RMS %.3f m/s "
                "(mean %+.3f)\n",
                r.tracking.forward_rms, r.tracking.forward_mean, r.tracking.lateral_rms, r.tracking.lateral_mean);
  }
  std::printf("  touchdowns %zu (crossing steps %d), max touchdown error %.3f m\n", r.touchdowns.size(),
              r.crossing_steps, r.max_touchdown_error);
  if (std::isnan(r.max_height_error)) {
    std::printf("  max |base height - command|, max |yaw|: not measured (no tick after 0.5 s before the fall)\n");
  } else {
    std::printf("  max |base height - command| %.3f m, max |yaw| %.3f rad\n", r.max_height_error, r.max_yaw);
  }
  std::printf("  leg self-collisions %llu (deepest %.4f m, min clearance %.4f m)\n",
              static_cast<unsigned long long>(r.self_collisions), r.max_penetration, r.min_capsule_clearance);
  if (options.print_steps) printStepReport(r.steps, push ? lo.push_start - 0.3 : 0.0, stdout);
  if (!options.out.empty()) {
    std::printf("  wrote %s/%s.{csv,json,svg}, %s_columns.csv, %s_feet.svg%s and steps.csv\n", options.out.c_str(),
                lo.scenario.c_str(), lo.scenario.c_str(), lo.scenario.c_str(),
                lo.walk_profile.empty() ? "" : (", " + lo.scenario + "_velocity.{csv,svg}, " + lo.scenario + "_path.svg").c_str());
  }
  if (log) {
    std::printf("  wrote %s (%llu messages; open it in Foxglove or with pat-sim view)\n", options.log.c_str(),
                static_cast<unsigned long long>(log->messageCount()));
  }
  return r.success() ? 0 : 1;
}

}  // namespace rmpwbc::sim::cli
