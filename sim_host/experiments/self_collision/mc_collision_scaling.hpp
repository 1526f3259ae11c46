// The scaling measurement that tests the paper's argument (RMPs scale better with the number of collision pairs
// than a CBF-QP): one controller tick per state of the whole 5 s manoeuvre, replayed kinematically so that every
// method sees the same states, for N = 1 .. 64 distinct pairs that are genuinely active: Mini Cheetah's shanks cut
// into 8 capsules each (mc_split_shank_model.hpp); the states those of the manoeuvre with its amplitude scaled so
// that the shanks come to `kScalingClearance` of each other without overlapping (as under a working avoidance),
// while the feet's targets are the original manoeuvre's, which goes through the other leg (so the nominal
// acceleration pushes the close pairs together and the CBF's rows bind, the RMP's leaves approach); the pairs
// ordered by how many ticks they spend within the activation distance. CBF (hard and slack) rows and RMP leaves use
// the same activation distance.
//
// Reported per (method, N): mean, p99 and max of the controller's update() wall time, the CBF QP's rows, active
// rows and iterations, the RMP's live leaves. The same replay runs under callgrind (collision_scaling_profile) for
// instruction counts that do not depend on the machine's load.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"
#include "sim_host/experiments/self_collision/mc_scaling_controller.hpp"

namespace rmpwbc::sim::mc {

inline constexpr double kScalingClearance = 0.003;      // m, the closest approach of the replayed manoeuvre
inline constexpr double kScalingActivation = 0.05;      // m, CBF activation distance = RMP switch-off distance
inline constexpr double kScalingAlpha = 100.0;          // 1/s, the CBF's: its rows bind on this trajectory

struct ScalingTrajectory {
  Manoeuvre manoeuvre;
  double control_period = 0.001;
  std::vector<Robot::ConfigVector> q;
  std::vector<Robot::TangentVector> v;
  std::vector<std::array<wbc::PointReference, kNumFeet>> feet;  // world frame
  std::vector<std::pair<int, int>> pairs;  // every cross-leg pair of ScalingRobot, most active first
  std::vector<int> active_ticks;           // per pair: ticks within kScalingActivation
};

// The manoeuvre with its amplitudes scaled so that the closest approach of any two shanks is `clearance`.
Manoeuvre closeManoeuvre(double clearance = kScalingClearance);
ScalingTrajectory scalingTrajectory(double duration = 5.0);

// "cbf" (hard rows), "cbf-slack", "rmp", "apf", "none", with the activation distance above, torque limits known to
// all, the CBF's alpha as given and the tuned RMP's parameters (mc-sim collision-tune's choice, with r = the
// activation distance).
collision::FixedBaseCollisionConfig scalingConfig(const std::string& method, double alpha);

struct ScalingPoint {
  std::string method;
  int pairs = 0;
  int ticks = 0;
  double mean_us = 0.0, p99_us = 0.0, max_us = 0.0;
  double within_mean = 0.0;                     // pairs within the activation distance per tick
  double rows_mean = 0.0, active_mean = 0.0, iterations_mean = 0.0;  // CBF
  int rows_max = 0, active_max = 0, iterations_max = 0;
  double leaves_mean = 0.0;                     // RMP: pairs with a non-zero metric
  int leaves_max = 0;
  int failed_ticks = 0;                         // controller result not kOk (CBF infeasible counted here)
};

// Replays every `stride`-th state of `traj` through `method` with the first `pairs` pairs. `before`/`after`, if
// given, run around each update() (callgrind's toggles).
ScalingPoint measureScaling(const std::string& method, int pairs, const ScalingTrajectory& traj, int stride = 1,
                            void (*before)() = nullptr, void (*after)() = nullptr, double alpha = kScalingAlpha);

inline const std::vector<int>& scalingPairCounts() {
  static const std::vector<int> counts = {1, 2, 4, 8, 16, 32, 48, 64};
  return counts;
}

}  // namespace rmpwbc::sim::mc
