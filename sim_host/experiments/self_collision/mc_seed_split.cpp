#include "sim_host/experiments/self_collision/mc_seed_split.hpp"

#include <stdexcept>
#include <string>

namespace rmpwbc::sim::mc {

SeedSplit::SeedSplit(int training, int held_out) : training_(training), held_out_(held_out) {
  if (training < 1 || static_cast<std::uint64_t>(training) >= kHeldOutBase)
    throw std::invalid_argument("training seeds: between 1 and " + std::to_string(kHeldOutBase - 1));
  if (held_out < 1 || held_out > kMaxHeldOut)
    throw std::invalid_argument("held-out seeds: between 1 and " + std::to_string(kMaxHeldOut));
}

std::vector<std::uint64_t> SeedSplit::trainingSeeds() const {
  std::vector<std::uint64_t> s;
  for (int i = 1; i <= training_; ++i) s.push_back(static_cast<std::uint64_t>(i));
  return s;
}

std::vector<std::uint64_t> SeedSplit::heldOutSeeds() const {
  std::vector<std::uint64_t> s;
  for (int i = 1; i <= held_out_; ++i) s.push_back(kHeldOutBase + static_cast<std::uint64_t>(i));
  return s;
}

void SeedSplit::requireTraining(std::uint64_t s) {
  if (!isTrainingSeed(s))
    throw std::invalid_argument("seed " + std::to_string(s) + " is not a training seed (1 .. " +
                                std::to_string(kHeldOutBase - 1) + "): the tuning never sees held-out seeds");
}

void SeedSplit::requireHeldOut(std::uint64_t s) {
  if (!isHeldOutSeed(s))
    throw std::invalid_argument("seed " + std::to_string(s) + " is not a held-out seed (" +
                                std::to_string(kHeldOutBase + 1) + " .. " +
                                std::to_string(kHeldOutBase + static_cast<std::uint64_t>(kMaxHeldOut)) +
                                "): the held-out evaluation never reuses a training seed");
}

}  // namespace rmpwbc::sim::mc
