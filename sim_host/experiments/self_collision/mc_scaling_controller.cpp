#include "sim_host/experiments/self_collision/mc_scaling_controller.hpp"

namespace rmpwbc::wbc {
template class WholeBodyController<sim::mc::ScalingRobot, sim::mc::kScalingMaxPairs>;
}  // namespace rmpwbc::wbc
namespace rmpwbc::collision {
template class FixedBaseCollisionController<sim::mc::ScalingRobot, sim::mc::kScalingMaxPairs>;
}  // namespace rmpwbc::collision
