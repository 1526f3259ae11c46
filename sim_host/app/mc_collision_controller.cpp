#include "sim_host/app/mc_collision_controller.hpp"

namespace rmpwbc::collision {

template class FixedBaseCollisionController<robots::MiniCheetah, sim::mc::kMaxPairs>;

}  // namespace rmpwbc::collision
