// Test helper: builds byte streams of struct input_event records as a pad (through the kernel) would deliver
// them: each frame's events and its SYN_REPORT with one timestamp.
#pragma once

#include <linux/input.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "hal/gamepad/input_event_stream.hpp"

namespace rmpwbc::hal::gamepad::test {

struct Ev {
  std::uint16_t type;
  std::uint16_t code;
  std::int32_t value;
};

class StreamWriter {
 public:
  // One frame at time `t_us` (microseconds of the device clock).
  void frame(std::int64_t t_us, std::initializer_list<Ev> events) {
    for (const Ev& e : events) record(t_us, e.type, e.code, e.value);
    record(t_us, EV_SYN, SYN_REPORT, 0);
  }
  void record(std::int64_t t_us, std::uint16_t type, std::uint16_t code, std::int32_t value) {
    InputEventRecord r;
    r.sec = 1'700'000'000 + t_us / 1'000'000;  // a realistic clock, as the kernel's
    r.usec = t_us % 1'000'000;
    r.type = type;
    r.code = code;
    r.value = value;
    const std::size_t at = bytes.size();
    bytes.resize(at + kInputEventSize);
    encodeInputEvent(r, bytes.data() + at);
  }
  void raw(std::initializer_list<std::uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
  std::vector<std::uint8_t> bytes;
};

}  // namespace rmpwbc::hal::gamepad::test
