// A lock-free single-producer single-consumer ring of fixed capacity: the real-time thread pushes, one other
// thread pops. push() never blocks and never allocates: when the ring is full the element is dropped and
// counted, so the producer's timing never depends on the consumer (the log writer may fall behind; the control
// tick must not). Capacity is a power of two; elements are plain values whose copy cannot throw or allocate
// (fixed-size Eigen types included).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace rmpwbc::hal::rt {

template <typename T, std::size_t kCapacity>
class SpscRing {
  static_assert(kCapacity >= 2 && (kCapacity & (kCapacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "elements are plain values copied between threads");

 public:
  // Producer only. Returns false (and counts a drop) when full.
  bool push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= kCapacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (kCapacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. Returns false when empty.
  bool pop(T& value) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    value = slots_[tail & (kCapacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer only: a copy of the newest element still in the ring, without taking anything (false when empty). Safe
  // while the producer goes on: it can write that slot again only after the consumer's index has passed it.
  bool peekNewest(T& value) const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    value = slots_[(head - 1) & (kCapacity - 1)];
    return true;
  }

  [[nodiscard]] std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t pushed() const { return head_.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() { return kCapacity; }

 private:
  // Producer and consumer indices on their own cache lines: no false sharing between the two threads.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
  std::array<T, kCapacity> slots_{};
};

}  // namespace rmpwbc::hal::rt
