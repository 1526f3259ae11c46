// Training and held-out seeds of the Mini Cheetah tuning, disjoint by construction: training seeds are
// 1 .. k (k < kHeldOutBase), held-out seeds are kHeldOutBase + 1 .. kHeldOutBase + n. A seed's range says what it
// is, so no list can put a tuning seed among the held-out ones (or the other way round); the tuning and the
// held-out evaluation each refuse a seed from the other's range (tested).
#pragma once

#include <cstdint>
#include <vector>

namespace rmpwbc::sim::mc {

class SeedSplit {
 public:
  static constexpr std::uint64_t kHeldOutBase = 1000000;
  static constexpr int kMaxHeldOut = 1000000;

  // Throws std::invalid_argument unless 1 <= training < kHeldOutBase and 1 <= held_out <= kMaxHeldOut.
  SeedSplit(int training, int held_out);

  [[nodiscard]] std::vector<std::uint64_t> trainingSeeds() const;
  [[nodiscard]] std::vector<std::uint64_t> heldOutSeeds() const;
  [[nodiscard]] int trainingCount() const { return training_; }
  [[nodiscard]] int heldOutCount() const { return held_out_; }

  static constexpr bool isTrainingSeed(std::uint64_t s) { return s >= 1 && s < kHeldOutBase; }
  static constexpr bool isHeldOutSeed(std::uint64_t s) {
    return s > kHeldOutBase && s <= kHeldOutBase + static_cast<std::uint64_t>(kMaxHeldOut);
  }
  // Throw std::invalid_argument naming the seed if it is not of the expected kind.
  static void requireTraining(std::uint64_t s);
  static void requireHeldOut(std::uint64_t s);

 private:
  int training_;
  int held_out_;
};

}  // namespace rmpwbc::sim::mc
