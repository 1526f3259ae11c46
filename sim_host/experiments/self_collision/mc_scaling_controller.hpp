// The scaling measurement's controller: the fixed-base collision controller (and its WBC) for Mini Cheetah with
// shanks split into 8 capsules each (mc_split_shank_model.hpp), up to 64 commanded pairs, each compiled once
// (mc_scaling_controller.cpp) like the experiment's own (mc_collision_controller.hpp).
#pragma once

#include "firmware/collision/fixed_base_collision_controller.hpp"
#include "sim_host/experiments/self_collision/mc_split_shank_model.hpp"

namespace rmpwbc::sim::mc {
inline constexpr int kScalingSegments = 8;
using ScalingRobot = SplitShankMiniCheetah<kScalingSegments>;
inline constexpr int kScalingMaxPairs = 64;
}  // namespace rmpwbc::sim::mc

namespace rmpwbc::wbc {
extern template class WholeBodyController<sim::mc::ScalingRobot, sim::mc::kScalingMaxPairs>;
}  // namespace rmpwbc::wbc
namespace rmpwbc::collision {
extern template class FixedBaseCollisionController<sim::mc::ScalingRobot, sim::mc::kScalingMaxPairs>;
}  // namespace rmpwbc::collision

namespace rmpwbc::sim::mc {
using ScalingController = collision::FixedBaseCollisionController<ScalingRobot, kScalingMaxPairs>;
}  // namespace rmpwbc::sim::mc
