// Instruction counts of the controller tick, one per tick, for the instruction-budget test
// (check_tick_instructions.sh runs this under callgrind). Pat stands, is commanded to step in place at 0.1 s and
// steps for the rest of the run, in closed loop with the ODE simulation through the HAL motor bus; only the
// controller's update() is counted (callgrind collects between the toggles), and after each tick a dump labelled
//   "tick=<k> kind=<plain|mpc|tvr|mpc+tvr>"
// closes that tick's count (mpc: the MPC solved this tick; tvr: the footstep planner ran).
//
// usage: tick_instruction_profile [duration_s [vx vy yaw_rate]]
//   (default 1.0 s of stepping in place; with a velocity, the walk command - m/s, m/s, rad/s, body frame - is given
//   with the step command and Pat walks and turns from the first step on; outside valgrind it runs without counting)
#include <valgrind/callgrind.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"

namespace {

using rmpwbc::sim::PatController;

struct CountedController {
  PatController* controller = nullptr;
  long long ticks = 0;
  rmpwbc::control::ControllerResult update(const PatController::Sensors& sensors, PatController::Commands& commands) {
    CALLGRIND_TOGGLE_COLLECT;
    const rmpwbc::control::ControllerResult r = controller->update(sensors, commands);
    CALLGRIND_TOGGLE_COLLECT;
    const auto& st = controller->status();
    const char* kind = st.mpc_solved ? (st.footstep_planned ? "mpc+tvr" : "mpc") : (st.footstep_planned ? "tvr" : "plain");
    char label[64];
    std::snprintf(label, sizeof label, "tick=%lld kind=%s", ticks, kind);
    CALLGRIND_DUMP_STATS_AT(label);
    ++ticks;
    return r;
  }
};

}  // namespace

int main(int argc, char** argv) {
  double duration = 1.0;
  if (argc > 1) {
    char* end = nullptr;
    duration = std::strtod(argv[1], &end);
    if (end == argv[1] || *end != '\0' || !(duration > 0.0) || duration > 60.0) {
      std::fprintf(stderr, "tick_instruction_profile: duration must be a number of seconds in (0, 60], got '%s'\n",
                   argv[1]);
      return 2;
    }
  }
  bool walk = false;
  double velocity[3] = {0.0, 0.0, 0.0};
  if (argc == 5) {
    walk = true;
    for (int i = 0; i < 3; ++i) {
      char* end = nullptr;
      velocity[i] = std::strtod(argv[2 + i], &end);
      if (end == argv[2 + i] || *end != '\0' || !(std::abs(velocity[i]) <= 2.0)) {
        std::fprintf(stderr, "tick_instruction_profile: velocity must be three numbers in [-2, 2], got '%s'\n",
                     argv[2 + i]);
        return 2;
      }
    }
  } else if (argc > 2) {
    std::fprintf(stderr, "usage: tick_instruction_profile [duration_s [vx vy yaw_rate]]\n");
    return 2;
  }
  if (RUNNING_ON_VALGRIND == 0) std::fprintf(stderr, "tick_instruction_profile: not under valgrind, nothing counted\n");
  const auto config = rmpwbc::control::loadLocomotionConfig(RMPWBC_SOURCE_DIR "/sim_host/config/pat.cfg");
  auto sim = rmpwbc::sim::makePatSimulation(rmpwbc::sim::standingConfiguration({}));
  auto controller = std::make_unique<PatController>();
  if (const char* error = controller->setConfig(config)) {
    std::fprintf(stderr, "tick_instruction_profile: configuration refused: %s\n", error);
    return 1;
  }
  CountedController counted{controller.get()};
  bool commanded = false;
  const auto ticks = static_cast<long long>(duration / 0.002 + 0.5);
  sim->run(counted, ticks, [&](const auto& s, const auto&) {
    if (!commanded && s.time() > 0.1) {
      controller->command({rmpwbc::gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      if (walk) {
        controller->command({rmpwbc::gait::CommandType::kWalk, Eigen::Vector2d(velocity[0], velocity[1]), velocity[2]});
      }
      commanded = true;
    }
    return true;
  });
  const bool up = sim->q()[2] > 0.3 && controller->status().safety == rmpwbc::safety::SafetyState::kRunning;
  if (walk) {
    // Say how far it went: a walking profile that stood still would measure the stepping tick again.
    std::printf("walk command vx %.3f vy %.3f yaw rate %.3f: base at x %.3f y %.3f m, yaw %.3f rad\n", velocity[0],
                velocity[1], velocity[2], sim->q()[0], sim->q()[1], rmpwbc::sim::trueYaw(*sim));
  }
  std::printf("ticks %lld, robot %s\n", counted.ticks, up ? (walk ? "walking" : "stepping") : "DOWN OR STOPPED");
  return up ? 0 : 1;
}
