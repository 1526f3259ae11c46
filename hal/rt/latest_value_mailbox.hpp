// A lock-free, wait-free mailbox for the latest value of something one thread writes and another reads (a triple
// buffer): the writer never waits for the reader, the reader never waits for the writer, a read is never torn,
// and the reader always gets the newest complete value (older ones are simply overwritten: this is state, not a
// queue of events; for events use spsc_ring.hpp). Each of the three slots is owned by exactly one side at a time,
// ownership passing through one atomic exchange (acquire-release), so there is no data race to reason about (and
// ThreadSanitizer agrees). No allocation; T is a plain value.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace rmpwbc::hal::rt {

template <typename T>
class LatestValueMailbox {
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>, "a plain value");

 public:
  // Writer only: publishes `value` as the latest.
  void write(const T& value) {
    slots_[back_] = value;
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
    writes_.fetch_add(1, std::memory_order_relaxed);
  }

  // Reader only: takes the latest value if one arrived since the last take (returns true), and latest() is it.
  bool take() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    return true;
  }
  // Reader only: the value of the last take() (a default T before the first).
  [[nodiscard]] const T& latest() const { return slots_[front_]; }

  [[nodiscard]] std::uint64_t writes() const { return writes_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  std::array<T, 3> slots_{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // the writer's slot
  alignas(64) std::uint8_t front_ = 2;  // the reader's slot
  alignas(64) std::atomic<std::uint64_t> writes_{0};
};

}  // namespace rmpwbc::hal::rt
