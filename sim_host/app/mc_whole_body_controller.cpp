#include "sim_host/app/mc_collision_controller.hpp"

namespace rmpwbc::wbc {

template class WholeBodyController<robots::MiniCheetah, sim::mc::kMaxPairs>;

}  // namespace rmpwbc::wbc
