// A fixed-capacity FIFO of CAN frames. No allocation after construction; push fails (returns false) when full so
// the caller decides what an overrun means (the in-process bus reports it as a bus error, as a real controller
// would report a lost frame).
#pragma once

#include <array>
#include <cstddef>

#include "hal/can/can_frame.hpp"

namespace rmpwbc::hal::can {

template <std::size_t kCapacity>
class FrameRing {
  static_assert(kCapacity > 0, "a ring needs room for at least one frame");

 public:
  [[nodiscard]] bool push(const CanFrame& frame) {
    if (size_ == kCapacity) return false;
    frames_[(head_ + size_) % kCapacity] = frame;
    ++size_;
    return true;
  }

  [[nodiscard]] bool pop(CanFrame& frame) {
    if (size_ == 0) return false;
    frame = frames_[head_];
    head_ = (head_ + 1) % kCapacity;
    --size_;
    return true;
  }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  static constexpr std::size_t capacity() { return kCapacity; }

 private:
  std::array<CanFrame, kCapacity> frames_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace rmpwbc::hal::can
