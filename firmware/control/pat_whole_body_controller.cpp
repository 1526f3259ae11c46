#include "firmware/control/pat_whole_body_controller.hpp"

namespace rmpwbc::wbc {

template class WholeBodyController<robots::Pat, control::kPatCollisionPairs>;

}  // namespace rmpwbc::wbc
