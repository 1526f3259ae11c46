// Shared set-up of the collision tests: Mini Cheetah welded upside down on its manoeuvre at time t, the model
// evaluated, and a controller command with the feet's targets and the pairs.
#pragma once

#include <array>

#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"

namespace rmpwbc::test {

template <int kPairs>
struct McState {
  using Ctrl = collision::FixedBaseCollisionController<sim::mc::Robot, kPairs>;
  sim::mc::Robot::ConfigVector q;
  sim::mc::Robot::TangentVector v;
  sim::mc::Robot::Data d;
  typename Ctrl::Command cmd;
};

// The first `pairs` of the scenario's 24 pairs (cycled if more are asked for).
template <int kPairs>
McState<kPairs> mcState(double t, int pairs = sim::mc::kMaxPairs, const sim::mc::Manoeuvre& m = {}) {
  McState<kPairs> s;
  sim::mc::manoeuvreState(m, t, s.q, s.v);
  McState<kPairs>::Ctrl::Wbc::computeModel(s.d, s.q, s.v);
  const Eigen::Matrix3d Rw = sim::mc::weldedRotation();
  s.cmd.body_orientation.rotation = Rw;
  std::array<wbc::PointReference, sim::mc::kNumFeet> feet{};
  sim::mc::manoeuvreFeet(m, t, feet);
  for (std::size_t f = 0; f < feet.size(); ++f) {
    s.cmd.foot[f].position = Rw * feet[f].position;
    s.cmd.foot[f].velocity = Rw * feet[f].velocity;
    s.cmd.foot[f].acceleration = Rw * feet[f].acceleration;
  }
  const auto list = sim::mc::collisionPairs();
  s.cmd.num_pairs = pairs;
  for (int i = 0; i < pairs; ++i) {
    const auto& p = list[static_cast<std::size_t>(i) % list.size()];
    s.cmd.pairs[static_cast<std::size_t>(i)] = {p.first, p.second};
  }
  return s;
}

}  // namespace rmpwbc::test
