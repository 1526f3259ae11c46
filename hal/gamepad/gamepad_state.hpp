// What a gamepad's event stream says about the pad: the value of every absolute axis, which keys are held and how
// often each was pressed, applied one whole frame (up to SYN_REPORT) at a time so that the state is never half of
// one report and half of the next. Axes are normalised to [-1, 1] with the device's range and flat zone
// (EVIOCGABS) where known, with the common gamepad stick's (xpad: -32768..32767, flat 128) otherwise.
// Fixed size, no allocation.
#pragma once

#include <linux/input.h>

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>

#include "hal/gamepad/input_event_stream.hpp"

namespace rmpwbc::hal::gamepad {

inline constexpr int kAxisCount = ABS_CNT;  // 64
inline constexpr int kKeyCount = KEY_CNT;   // 768

struct AxisRange {
  std::int32_t minimum = -32768;
  std::int32_t maximum = 32767;
  std::int32_t flat = 128;  // raw units around the centre reported as 0 (the stick's rest position wanders)
  bool from_device = false; // read with EVIOCGABS (false: these defaults)
};

// [-1, 1]: the centre of the range maps to 0, its ends to -1 and +1; within `flat` of the centre 0, outside it
// the flat zone is subtracted and the rest rescaled, so the value is continuous and reaches +-1. A range with
// minimum >= maximum gives 0.
double normalizeAxis(std::int32_t value, const AxisRange& range);

struct GamepadStateCounters {
  std::uint64_t frames = 0;
  std::uint64_t axis_events = 0;
  std::uint64_t key_events = 0;
  std::uint64_t other_events = 0;  // EV_MSC, EV_REL, ... (counted, not interpreted)
};

class GamepadState {
 public:
  // A new device: every axis at the centre of its range, no key held, press counts zero; counters stay.
  void clear();
  // One frame from InputEventStream (events without the SYN_REPORT).
  void apply(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync);

  void setRange(int axis, const AxisRange& range);
  // Re-read state (EVIOCGABS value, EVIOCGKEY), e.g. after SYN_DROPPED: a key that went down counts as a press.
  void setAxisValue(int axis, std::int32_t value);
  void setKeyHeld(int key, bool held);

  [[nodiscard]] std::int32_t axisValue(int axis) const;
  [[nodiscard]] const AxisRange& range(int axis) const;
  [[nodiscard]] double axis(int axis) const;  // normalised
  [[nodiscard]] bool held(int key) const;
  [[nodiscard]] std::uint32_t presses(int key) const;  // 0 -> 1 transitions since clear()
  [[nodiscard]] const GamepadStateCounters& counters() const { return counters_; }
  // The timestamp of the last frame's SYN_REPORT (the device's clock).
  [[nodiscard]] std::int64_t lastFrameSec() const { return last_sec_; }
  [[nodiscard]] std::int64_t lastFrameUsec() const { return last_usec_; }

 private:
  static bool validAxis(int a) { return a >= 0 && a < kAxisCount; }
  static bool validKey(int k) { return k >= 0 && k < kKeyCount; }

  std::array<std::int32_t, kAxisCount> values_{};
  std::array<AxisRange, kAxisCount> ranges_{};
  std::bitset<kKeyCount> held_{};
  std::array<std::uint32_t, kKeyCount> presses_{};
  GamepadStateCounters counters_{};
  std::int64_t last_sec_ = 0, last_usec_ = 0;
};

}  // namespace rmpwbc::hal::gamepad
