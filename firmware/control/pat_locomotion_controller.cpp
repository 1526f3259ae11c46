#include "firmware/control/pat_locomotion_controller.hpp"

namespace rmpwbc::control {

template class BipedLocomotionController<robots::Pat>;

}  // namespace rmpwbc::control
