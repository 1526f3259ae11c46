// Closed loop of the parts owned by gait/, planning/ and mpc/ around the SRB simulation: the gait schedules, TVR
// places the swing foot at mid-swing (the foot lands exactly there: the SRB has massless legs), the MPC computes
// the forces that the simulation applies. Used by the MPC tests and benchmarks.
#pragma once

#include <array>
#include <memory>

#include "firmware/gait/gait_scheduler.hpp"
#include "firmware/mpc/convex_mpc.hpp"
#include "firmware/planning/tvr_planner.hpp"
#include "test/mpc/srb_simulation.hpp"

namespace rmpwbc::mpc::test {

inline constexpr int kHorizon = kDefaultHorizon;
using Mpc = ConvexMpc<kHorizon>;

struct LocomotionLoop {
  gait::GaitScheduler gait;
  planning::TvrPlanner planner;
  std::unique_ptr<Mpc> mpc = std::make_unique<Mpc>();  // large: on the heap, allocated at start-up
  SrbSimulation sim;
  std::array<Eigen::Vector3d, kNumFeet> feet{Eigen::Vector3d(0.0, 0.09, 0.0), Eigen::Vector3d(0.0, -0.09, 0.0)};
  planning::TvrOutput plan{};
  int pending_first = 0;  // plan.steps[pending_first..num_steps) have not landed yet
  std::array<bool, kNumFeet> was_in_contact{true, true};
  gait::ContactSchedule<kHorizon> schedule{};
  MpcCommand command{};
  Mpc::Output output{};
  std::array<Eigen::Vector3d, kNumFeet> applied{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  gait::GaitState last_gait{};
  double time = 0.0;
  double control_period = 0.002;  // s, gait + MPC rate
  double sim_dt = 0.001;          // s
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();

  LocomotionLoop() {
    command.height = 0.40;
    sim.position = Eigen::Vector3d(0.0, 0.0, command.height);
  }

  MpcFootholds footholds() const {
    MpcFootholds h;
    h.current = feet;
    for (int i = pending_first; i < plan.num_steps; ++i) {
      const auto& step = plan.steps[static_cast<std::size_t>(i)];
      const auto f = static_cast<std::size_t>(gait::index(step.foot));
      if (h.num_planned[f] < kMaxPlannedFootholds) {
        h.planned[f][static_cast<std::size_t>(h.num_planned[f]++)] =
            Eigen::Vector3d(step.position.x(), step.position.y(), 0.0);
      }
    }
    return h;
  }

  // One control tick: gait, planner (when due), MPC; then the simulation runs for one control period.
  void tick(const gait::GaitCommand& gait_command) {
    const gait::GaitState& g = gait.update(time, gait_command);
    last_gait = g;
    // Touchdowns: the foot lands where the plan put it.
    for (int f = 0; f < kNumFeet; ++f) {
      const auto fu = static_cast<std::size_t>(f);
      if (!was_in_contact[fu] && g.feet[fu].in_contact && pending_first < plan.num_steps &&
          gait::index(plan.steps[static_cast<std::size_t>(pending_first)].foot) == f) {
        const auto& p = plan.steps[static_cast<std::size_t>(pending_first++)].position;
        feet[fu] = Eigen::Vector3d(p.x(), p.y(), 0.0);
      }
      was_in_contact[fu] = g.feet[fu].in_contact;
    }
    const SrbState s = sim.state();
    if (g.footstep_plan_due) {
      planning::TvrInput in;
      in.com_position = s.position.head<2>();
      in.com_velocity = s.linear_velocity.head<2>();
      in.com_height = command.height;
      in.swing_foot = g.phase_foot;
      in.stance_foot = feet[static_cast<std::size_t>(gait::index(gait::otherFoot(g.phase_foot)))].head<2>();
      in.time_to_switch = g.time_to_touchdown;
      in.step_duration = g.step_duration;
      in.reference_position = reference;
      in.commanded_velocity = g.commanded_velocity;
      planner.plan(in, plan);
      pending_first = 0;
    }
    gait.contactSchedule(mpc->parameters().dt, mpc->parameters().horizon_steps, schedule);
    command.position = reference;
    command.velocity = g.commanded_velocity;
    mpc->update(s, command, schedule, footholds(), output);
    applied = output.forces;
    const int substeps = static_cast<int>(std::lround(control_period / sim_dt));
    for (int i = 0; i < substeps; ++i) sim.step(applied, feet, sim_dt);
    time += control_period;
    reference += g.commanded_velocity * control_period;
  }
};

}  // namespace rmpwbc::mpc::test
