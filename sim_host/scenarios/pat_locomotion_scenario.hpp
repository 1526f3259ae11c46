// Pat's locomotion scenarios under the full controller (firmware/control/biped_locomotion_controller.hpp), through
// the HAL MotorBus and the emulated MIT-mode motors on the in-process CAN bus:
//   step: stepping in place for the duration;
//   walk: stepping with a velocity command (constant, or a scripted course: walk_profile.hpp);
//   push: stepping in place with one push on the base (the paper's Fig. 4 experiment), under a strategy:
//         baseline     - conservative stepping region (no leg crossing), collision RMPs on;
//         proposed     - extended stepping region (leg crossing allowed), collision RMPs on (the paper's);
//         no-avoidance - extended stepping region, collision RMPs off.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "firmware/control/locomotion_config.hpp"
#include "sim_host/scenarios/pat_run_frame.hpp"
#include "sim_host/scenarios/pat_step_report.hpp"
#include "sim_host/scenarios/pat_velocity_tracking.hpp"
#include "sim_host/scenarios/walk_profile.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "sim_host/simulation/run_recorder.hpp"

namespace rmpwbc::sim {

enum class PushStrategy { kBaseline, kProposed, kNoAvoidance };
const char* toString(PushStrategy strategy);

struct LocomotionScenarioOptions {
  std::string scenario = "step";              // "step", "walk" or "push"
  double duration = 10.0;                     // s
  std::uint64_t seed = 1;
  std::string config_path;                    // empty: the source tree's sim_host/config/pat.cfg
  // If set, used instead of reading config_path (config_path then only names it): a sweep reads the file once, so
  // an edit during a long sweep cannot change its later trials.
  std::optional<control::LocomotionConfig> config;
  bool true_state = false;                    // feed the controller the simulator's state instead of the estimate
  double step_start = 0.1;                    // s, when the step-in-place command is given
  double push_force = 0.0;                    // N
  double push_direction_deg = 90.0;           // transverse plane: 0 = +x (forward), 90 = +y (left)
  double push_start = 2.462;                  // s; T2 with pat.cfg: the middle of a right swing (left foot in stance)
  double push_duration = 0.02;                // s (paper: 20 ms)
  PushStrategy strategy = PushStrategy::kProposed;
  // Branching (push_sweep_branching.hpp): if set, called once, at the end of the per-tick work that follows
  // control tick number `branch_tick` (the simulation then stands at branch_tick * control_period), with the
  // simulation, so that the caller can save the run there (fork) and add a push. Returning false ends the run.
  std::int64_t branch_tick = -1;
  std::function<bool(PatSimulation&)> on_branch;
  // Every tick as a PatRunFrame (pat_run_frame.hpp): handed to on_frame (e.g. the MCAP log, pat_run_log.hpp, which
  // so needs no memory per tick) and, if record_frames, kept in result.frames. Both off for sweeps.
  std::function<void(const PatRunFrame&)> on_frame;
  bool record_frames = false;
  // One row per tick in result.table (locomotionColumns()), for the CSV and plots of a single run. Off for sweeps:
  // they keep only the result's summary, and a table is about 1 kB per tick that each branched trial would copy.
  bool record_table = true;
  // How long a robot that fell (base below the fall height) is simulated on, so that a single run's log and replay
  // show the fall. Sweep trials end at the fall (0): a fallen trial has failed whatever follows, and what follows
  // (legs folding on the ground) is no step. A safety stop without a fall always runs on for 0.5 s.
  double time_after_fall = 0.5;
  // One record per swing in result.steps (pat_step_report.hpp): plans, footholds, margins. Off for sweeps.
  bool record_steps = false;
  // walk: the operator's velocity commands over time (pat-sim walk --vx/--vy/--yaw-rate is one setpoint at 0 s).
  // Also with "push": a push while walking (the sweep's walking pushes).
  WalkProfile walk_profile;
};

struct Touchdown {
  int foot = 0;
  double time = 0.0;
  double x = 0.0, y = 0.0;            // m, where the foot landed (world)
  double target_x = 0.0, target_y = 0.0;
  bool crossed = false;               // landed across the stance foot (left foot right of the right foot)
};

struct LocomotionScenarioResult {
  bool fallen = false;                // base below 0.25 m (the paper's failure criterion)
  double fall_time = -1.0;
  bool safety_stop = false;           // the controller's supervisor stopped the robot
  std::string safety_reason;
  double safety_time = -1.0;
  std::vector<Touchdown> touchdowns;
  int crossing_steps = 0;
  // m, true base height vs command and rad, |yaw|, over the ticks after the first 0.5 s until a fall; NaN (JSON
  // null, printed "not measured") when there was no such tick: a summary never shows a figure it did not measure.
  double max_height_error = 0.0;
  double max_yaw = 0.0;
  std::int64_t tracking_ticks = 0;    // how many ticks the two maxima are taken over
  double max_touchdown_error = 0.0;   // m, horizontal distance of a landing from its planned footstep
  // Leg collisions, the safety stop and touchdowns count until the robot fell (its tick included), not while it
  // lies on the ground: the summary does not depend on options.time_after_fall.
  std::uint64_t self_collisions = 0;  // shank/thigh capsule contacts begun
  double max_penetration = 0.0;       // m
  double min_capsule_clearance = 0.0; // m
  double simulated_time = 0.0;
  double wall_time = 0.0;
  double real_time_factor = 0.0;
  RunRecorder table;                  // one row per control tick (columns and units: locomotionColumns())
  std::vector<PatRunFrame> frames;    // one per control tick, if options.record_frames
  std::vector<StepRecord> steps;      // one per swing, if options.record_steps
  std::vector<TouchdownPose> touchdown_poses;  // the true CoM and yaw at each touchdown (walk_profile given)
  VelocityTracking tracking;          // commanded vs achieved velocity per gait cycle (walk_profile given)
  [[nodiscard]] bool success() const { return !fallen && !safety_stop && self_collisions == 0; }
};

// The per-tick table's columns: name, unit, meaning (written beside the CSV as <scenario>_columns.csv).
struct ColumnSpec {
  std::string name, unit, meaning;
};
const std::vector<ColumnSpec>& locomotionColumns();

// Throws std::runtime_error (or config::ConfigError) on a bad configuration.
LocomotionScenarioResult runLocomotionScenario(const LocomotionScenarioOptions& options);

// Writes <folder>/<scenario>.csv, <scenario>_columns.csv (units), .json, .svg (time series) and <scenario>_feet.svg
// (top view of the foot paths); with a walk profile also <scenario>_velocity.{csv,svg} (commanded vs achieved
// velocity per gait cycle) and <scenario>_path.svg (the base's path from above with heading ticks and footholds).
void writeLocomotionOutputs(const LocomotionScenarioOptions& options, const LocomotionScenarioResult& result,
                            const std::string& folder);

}  // namespace rmpwbc::sim
