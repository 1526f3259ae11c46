// Pat's locomotion controller, compiled once (pat_locomotion_controller.cpp, library rmpwbc::pat_locomotion).
// Every other translation unit sees only this explicit instantiation declaration, so it neither instantiates nor
// optimises the estimator, MPC and whole-body controller behind update() again. That instantiation was most of
// the project's compile time: about 590 s per translation unit under AddressSanitizer, in a dozen units.
#pragma once

#include <type_traits>

#include "firmware/control/biped_locomotion_controller.hpp"
#include "firmware/control/pat_whole_body_controller.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::control {

extern template class BipedLocomotionController<robots::Pat>;
using PatLocomotionController = BipedLocomotionController<robots::Pat>;
// Its whole-body controller is the one compiled in pat_whole_body_controller.cpp.
static_assert(std::is_same_v<PatLocomotionController::Wbc, PatWholeBodyController>);
// Its MPC is the one compiled in convex_mpc.cpp.
static_assert(std::is_same_v<PatLocomotionController::Mpc, mpc::ConvexMpc<mpc::kDefaultHorizon>>);

}  // namespace rmpwbc::control
