// pat-sim push: as step, with one push on the base (the paper's Fig. 4 experiment) under a strategy.
#include <memory>

#include "sim_host/experiments/push_recovery/push_sweep.hpp"
#include "sim_host/cli/pat_sim/commands.hpp"

namespace rmpwbc::sim::cli {

Command addPushCommand(CLI::App& root) {
  CLI::App* app = root.add_subcommand("push", "as step, with one push on the base centre of mass under a strategy");
  auto options = std::make_shared<LocomotionCommandOptions>();
  auto strategy = std::make_shared<std::string>("proposed");
  LocomotionScenarioOptions& s = options->scenario;
  s.scenario = "push";
  addLocomotionOptions(*app, *options);
  addReal(*app, "--push-force", s.push_force, "push in N (required, non-zero; negative: opposite direction)", -1e4, 1e4)
      ->required();
  addReal(*app, "--push-direction", s.push_direction_deg,
          "direction in deg in the transverse plane, 0 = forward (+x), 90 = left (+y) (default 90)", -360.0, 360.0);
  CLI::Option* push_start = addReal(*app, "--push-start", s.push_start,
                                    "s (default: T2 of the configuration's gait, the middle of the first swing one "
                                    "cycle after 2 s, as in the sweep; 2.462 with pat.cfg)",
                                    0.0, 3600.0);
  addReal(*app, "--push-duration", s.push_duration, "s (default 0.02, the paper's 20 ms)", 0.001, 10.0);
  addChoice(*app, "--strategy", *strategy,
            "baseline (conservative region), proposed (extended region + collision RMPs, default), no-avoidance "
            "(extended region, collision RMPs off)",
            {"baseline", "proposed", "no-avoidance"});
  return {app, [options, strategy, push_start] {
            LocomotionScenarioOptions& o = options->scenario;
            o.strategy = *strategy == "baseline"       ? PushStrategy::kBaseline
                         : *strategy == "no-avoidance" ? PushStrategy::kNoAvoidance
                                                       : PushStrategy::kProposed;
            if (o.push_force == 0.0) throw UsageError("--push-force 0 is no push: give a non-zero force");
            // Derived, not copied: a configuration with another gait gets its own T2.
            if (push_start->count() == 0) o.push_start = defaultPushStart(o.config_path);
            // A push that would start or end after the run is a push that never happens.
            checkPushWithinRun(o.push_start, o.push_duration, o.duration);
            return runLocomotionCommand(*options);
          }};
}

}  // namespace rmpwbc::sim::cli
