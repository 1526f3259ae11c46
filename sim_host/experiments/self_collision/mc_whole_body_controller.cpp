#include "sim_host/experiments/self_collision/mc_collision_controller.hpp"

namespace rmpwbc::wbc {

template class WholeBodyController<robots::MiniCheetah, sim::mc::kMaxPairs>;

}  // namespace rmpwbc::wbc
