// Which lead-in group and which of its trials a branched sweep's worker process runs next, shared by the forked
// workers through an anonymous shared mapping (push_sweep_branching.cpp).
//
// Workers first take whole groups in order, each running the group's lead-in once and forking its trials one by
// one. A group's trials are claimed one at a time from a counter of its own, so that when no group is left to
// start, an idle worker can join the group with the most trials not yet claimed: it runs that lead-in itself
// (deterministic, so its trials branch from the same state) and claims trials from the same counter. Without
// this, the last group ran alone on one core while the other core had nothing to do (up to about a group, 250
// trials, of wall time at the end of the paper's sweep). Joining costs one lead-in, about one trial, so a worker
// joins only a group with at least kMinTrialsToJoin unclaimed trials.
#pragma once

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rmpwbc::sim {

class BranchWorkQueue {
 public:
  static constexpr std::size_t kMinTrialsToJoin = 3;

  // `group_sizes[g]`: the number of trials of group g. Map before fork(): the children share the counters.
  explicit BranchWorkQueue(std::vector<std::size_t> group_sizes) : sizes_(std::move(group_sizes)) {
    bytes_ = sizeof(std::atomic<std::size_t>) * (1 + sizes_.size());
    void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::runtime_error("mmap failed");
    counters_ = static_cast<std::atomic<std::size_t>*>(p);
    for (std::size_t i = 0; i <= sizes_.size(); ++i) new (&counters_[i]) std::atomic<std::size_t>(0);
  }
  ~BranchWorkQueue() { ::munmap(counters_, bytes_); }
  BranchWorkQueue(const BranchWorkQueue&) = delete;
  BranchWorkQueue& operator=(const BranchWorkQueue&) = delete;

  // The group whose lead-in to run next: the next one not started, else the one with the most unclaimed trials
  // if it has at least kMinTrialsToJoin; groupCount() when there is nothing worth a lead-in.
  [[nodiscard]] std::size_t nextGroup() {
    const std::size_t g = counters_[0].fetch_add(1);
    if (g < sizes_.size()) return g;
    std::size_t best = sizes_.size(), most = kMinTrialsToJoin - 1;
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      if (unclaimed(i) > most) {
        most = unclaimed(i);
        best = i;
      }
    }
    return best;
  }

  // Claims the next trial of `group`: its position in the group, or the group's size when all are claimed.
  [[nodiscard]] std::size_t claimTrial(std::size_t group) {
    const std::size_t k = counters_[1 + group].fetch_add(1);
    return k < sizes_[group] ? k : sizes_[group];
  }

  [[nodiscard]] std::size_t groupCount() const { return sizes_.size(); }

 private:
  [[nodiscard]] std::size_t unclaimed(std::size_t group) const {
    const std::size_t claimed = counters_[1 + group].load();
    return claimed < sizes_[group] ? sizes_[group] - claimed : 0;
  }

  std::vector<std::size_t> sizes_;
  std::size_t bytes_ = 0;
  std::atomic<std::size_t>* counters_ = nullptr;
};

}  // namespace rmpwbc::sim
