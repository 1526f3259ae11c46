// Time of one TVR plan (three footsteps, clamped) and of one swing re-plan.
#include <benchmark/benchmark.h>

#include "firmware/planning/swing_trajectory.hpp"
#include "firmware/planning/tvr_planner.hpp"

namespace {

void BM_TvrPlan(benchmark::State& state) {
  rmpwbc::planning::TvrPlanner planner;
  rmpwbc::planning::TvrInput in;
  in.com_velocity = Eigen::Vector2d(0.2, 0.3);
  in.stance_foot = Eigen::Vector2d(0.0, 0.09);
  in.swing_foot = rmpwbc::gait::Foot::kRight;
  in.time_to_switch = 0.114;
  rmpwbc::planning::TvrOutput out;
  for (auto _ : state) {
    in.com_velocity.x() += 1e-9;
    planner.plan(in, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_TvrPlan);

void BM_SwingRetarget(benchmark::State& state) {
  rmpwbc::planning::SwingTrajectory swing;
  swing.start(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, -0.1, 0.0), 0.0, 0.228);
  double x = 0.1;
  for (auto _ : state) {
    x += 1e-9;
    swing.retarget(Eigen::Vector3d(x, -0.1, 0.0), 0.114);
    benchmark::DoNotOptimize(swing.evaluate(0.12));
  }
}
BENCHMARK(BM_SwingRetarget);

}  // namespace

BENCHMARK_MAIN();
