// A run-time view of a model::RobotDescription (which is templated on its sizes), so the ODE world can be compiled
// once in a .cpp file. The fixed-size facade SimWorld<...> (sim_world.hpp) builds the view and checks the sizes at
// compile time.
#pragma once

#include <cstddef>
#include <span>

#include "firmware/model/robot_description.hpp"

namespace rmpwbc::sim {

struct DescriptionView {
  const char* name = "";
  std::span<const model::BodyDescription> bodies;
  std::span<const model::FrameDescription> frames;
  std::span<const model::CapsuleDescription> capsules;
  std::span<const int> foot_frames;
  double foot_radius = 0.0;
  double total_mass = 0.0;
};

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
DescriptionView viewOf(const model::RobotDescription<kBodies, kFrames, kCapsules, kFeet>& d) {
  DescriptionView v;
  v.name = d.name;
  v.bodies = std::span<const model::BodyDescription>(d.bodies.data(), d.bodies.size());
  v.frames = std::span<const model::FrameDescription>(d.frames.data(), d.frames.size());
  v.capsules = std::span<const model::CapsuleDescription>(d.capsules.data(), d.capsules.size());
  v.foot_frames = std::span<const int>(d.foot_frames.data(), d.foot_frames.size());
  v.foot_radius = d.foot_radius;
  v.total_mass = d.total_mass;
  return v;
}

}  // namespace rmpwbc::sim
