// Pat's simulation scenarios. `stand`: Pat starts at a standing equilibrium built from the data sheet's posture
// (base 0.45 m up, joints near (0.16, -0.46, 1.2) per leg, adjusted so the feet touch the ground and the CoM is
// above them: the data sheet's exact angles have the feet 4.9 cm in the air and the CoM 4 cm ahead of them),
// holds it with the placeholder JointPdStandController, optionally takes a push on the base.
#pragma once

#include <cstdint>
#include <string>

#include "sim_host/simulation/run_recorder.hpp"

namespace rmpwbc::sim {

enum class PatActuation { kMitCan, kDirect };

struct StandScenarioOptions {
  double duration = 10.0;          // s
  std::uint64_t seed = 1;
  double push_force = 0.0;         // N, on the base CoM
  double push_direction_deg = 90;  // in the transverse plane: 0 = +x (forward), 90 = +y (left)
  double push_start = 3.0;         // s
  double push_duration = 0.02;     // s
  double base_height = 0.45;       // m, commanded
  PatActuation actuation = PatActuation::kMitCan;  // the robot's path; kDirect: torques without CAN (reference)
  bool record = true;              // keep the per-tick table
  bool balance = true;             // false: the pure joint-PD stand (falls: see the controller's comment)
};

struct StandScenarioResult {
  bool fallen = false;
  double fall_time = -1.0;
  double min_base_height = 0.0;
  double max_height_error = 0.0;         // m, max |z - command| over the run (until a fall)
  double final_base_height = 0.0;
  double max_lateral_excursion = 0.0;    // m, max |y - y0|
  std::uint64_t self_collisions = 0;
  double min_capsule_clearance = 0.0;
  double simulated_time = 0.0;
  double wall_time = 0.0;
  double real_time_factor = 0.0;
  std::int64_t ticks = 0;
  RunRecorder table;                      // one row per control tick (if record)
};

StandScenarioResult runStandScenario(const StandScenarioOptions& options);

// Writes <folder>/stand.csv, stand.json, stand.svg. Throws std::runtime_error on I/O errors.
void writeStandOutputs(const StandScenarioOptions& options, const StandScenarioResult& result,
                       const std::string& folder);

}  // namespace rmpwbc::sim
