// Pat's whole-body controller, with the locomotion controller's capacity of capsule pairs, compiled once
// (pat_whole_body_controller.cpp, library rmpwbc::pat_whole_body_controller). Its update() (hierarchy, RMP tree,
// WBIC QP) took 200 s of compile in each unit that used it; the controller, its tests and its benchmark share this
// one now.
#pragma once

#include "firmware/wbc/whole_body_controller.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace rmpwbc::control {

inline constexpr int kPatCollisionPairs = 4;

}  // namespace rmpwbc::control

namespace rmpwbc::wbc {

extern template class WholeBodyController<robots::Pat, control::kPatCollisionPairs>;

}  // namespace rmpwbc::wbc

namespace rmpwbc::control {

using PatWholeBodyController = wbc::WholeBodyController<robots::Pat, kPatCollisionPairs>;

}  // namespace rmpwbc::control
