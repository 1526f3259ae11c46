// A fixed-capacity delay line: push one sample per tick, read the sample pushed `delay` ticks ago. Models a
// sensor's latency without allocation. Before enough samples exist it returns the oldest one it has (the line is
// primed by reset()).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

namespace rmpwbc::sim {

template <typename T, int kCapacity>
class DelayLine {
 public:
  static_assert(kCapacity >= 1);
  static constexpr int kMaxDelay = kCapacity - 1;

  // Fills the line with `value` (as if it had been read for ever).
  void reset(const T& value) {
    buffer_.fill(value);
    head_ = 0;
  }

  void push(const T& value) {
    head_ = (head_ + 1) % kCapacity;
    buffer_[static_cast<std::size_t>(head_)] = value;
  }

  // The sample pushed `delay` pushes ago (0 = the newest); delay is clamped to [0, kMaxDelay].
  [[nodiscard]] const T& delayed(int delay) const {
    const int d = std::clamp(delay, 0, kMaxDelay);
    return buffer_[static_cast<std::size_t>((head_ - d + kCapacity) % kCapacity)];
  }

 private:
  std::array<T, kCapacity> buffer_{};
  int head_ = 0;
};

}  // namespace rmpwbc::sim
