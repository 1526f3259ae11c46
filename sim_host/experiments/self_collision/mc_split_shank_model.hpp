// Mini Cheetah with each shank's capsule cut into kSegments shorter capsules of the same radius (thighs as they
// are): the same robot, dynamics and kinematics (every static function is MiniCheetah's), but more distinct
// capsule pairs that are close at the same time. The scaling measurement's robot: the paper's argument is about
// the cost of many genuinely active pairs, and the real robot has only 4 neighbouring shank pairs; with 8
// segments the neighbouring shanks give 256 distinct pairs, each with its own witness points, of which the lower
// segments' pairs are close whenever the feet are.
#pragma once

#include <array>

#include "rmpwbc/robots/mini_cheetah_model.hpp"

namespace rmpwbc::sim::mc {

template <int kSegments>
struct SplitShankMiniCheetah : robots::MiniCheetah {
  static_assert(kSegments >= 1, "at least one segment per shank");
  static constexpr int kNumCapsules = 4 + 4 * kSegments;
  using DescriptionType = model::RobotDescription<MiniCheetah::kNumBodies, MiniCheetah::kNumFrames, kNumCapsules,
                                                  MiniCheetah::kNumFeet>;

  static constexpr DescriptionType describe() {
    const auto& base = MiniCheetah::kDescription;
    DescriptionType d{base.name, base.bodies, base.frames, {}, base.foot_frames, base.foot_radius, base.total_mass};
    int out = 0;
    for (const model::CapsuleDescription& c : base.capsules) {
      const bool shank = base.bodies[static_cast<std::size_t>(c.body)].parent > 0 &&
                         base.bodies[static_cast<std::size_t>(base.bodies[static_cast<std::size_t>(c.body)].parent)].parent > 0;
      const int pieces = shank ? kSegments : 1;
      for (int k = 0; k < pieces; ++k) {
        model::CapsuleDescription piece = c;
        for (std::size_t i = 0; i < 3; ++i) {
          piece.p0[i] = c.p0[i] + (c.p1[i] - c.p0[i]) * k / pieces;
          piece.p1[i] = c.p0[i] + (c.p1[i] - c.p0[i]) * (k + 1) / pieces;
        }
        d.capsules[static_cast<std::size_t>(out++)] = piece;
      }
    }
    return d;
  }
  static constexpr DescriptionType kDescription = describe();
};

}  // namespace rmpwbc::sim::mc
