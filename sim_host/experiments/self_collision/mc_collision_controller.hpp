// Mini Cheetah's controller for the self-collision experiment: the fixed-base collision controller with every
// pair of leg capsules that can touch, and the whole-body controller inside it, each compiled once
// (mc_collision_controller.cpp, mc_whole_body_controller.cpp). In one unit they took 400 s of compile, and the
// scenario and the collision tests each compiled them again.
#pragma once

#include "firmware/collision/fixed_base_collision_controller.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"

namespace rmpwbc::sim::mc {

using Robot = robots::MiniCheetah;
// Every pair of leg capsules that can touch: different legs (front/back, left/right, diagonal) and, within a
// leg, none (thigh and shank are parent and child: they meet at the knee by construction). 8 capsules: 24 pairs.
inline constexpr int kMaxPairs = 24;

}  // namespace rmpwbc::sim::mc

namespace rmpwbc::wbc {
extern template class WholeBodyController<robots::MiniCheetah, sim::mc::kMaxPairs>;
}  // namespace rmpwbc::wbc

namespace rmpwbc::collision {
extern template class FixedBaseCollisionController<robots::MiniCheetah, sim::mc::kMaxPairs>;
}  // namespace rmpwbc::collision

namespace rmpwbc::sim::mc {

using Controller = collision::FixedBaseCollisionController<Robot, kMaxPairs>;

}  // namespace rmpwbc::sim::mc
