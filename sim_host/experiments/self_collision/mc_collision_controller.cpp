#include "sim_host/experiments/self_collision/mc_collision_controller.hpp"

namespace rmpwbc::collision {

template class FixedBaseCollisionController<robots::MiniCheetah, sim::mc::kMaxPairs>;

}  // namespace rmpwbc::collision
