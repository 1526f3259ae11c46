// The scaling replay under callgrind (scripts/collision-scaling-instructions.sh runs it): for every method and
// pair count, the controller's update() is counted (callgrind collects only between the toggles around it) over
// every tick of the first `duration` seconds of the manoeuvre (default 0.5 s = 10 cycles; it repeats), and one
// dump per configuration is labelled "scaling=<method>:<pairs>:<ticks>". Instructions executed are a function of
// the binary and the input only, not of the machine's load.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim_host/experiments/self_collision/mc_collision_scaling.hpp"

namespace {
void collectOn() { CALLGRIND_TOGGLE_COLLECT; }
void collectOff() { CALLGRIND_TOGGLE_COLLECT; }
}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 0.5;
  const double alpha = argc > 2 ? std::atof(argv[2]) : rmpwbc::sim::mc::kScalingAlpha;
  if (!(duration > 0.0) || duration > 5.0 || !(alpha > 0.0)) {
    std::fprintf(stderr, "usage: collision_scaling_profile [duration_s in (0, 5]] [cbf alpha > 0]\n");
    return 2;
  }
  const auto traj = rmpwbc::sim::mc::scalingTrajectory(duration);
  for (const char* method : {"cbf", "cbf-slack", "rmp"}) {
    for (int n : rmpwbc::sim::mc::scalingPairCounts()) {
      const auto p = rmpwbc::sim::mc::measureScaling(method, n, traj, 1, collectOn, collectOff, alpha);
      const std::string label = std::string("scaling=") + method + ":" + std::to_string(n) + ":" + std::to_string(p.ticks);
      CALLGRIND_DUMP_STATS_AT(label.c_str());
      std::printf("%s %d ticks %d rows %.2f active %.2f iterations %.2f leaves %.2f failed %d\n", method, n, p.ticks,
                  p.rows_mean, p.active_mean, p.iterations_mean, p.leaves_mean, p.failed_ticks);
    }
  }
  return 0;
}
