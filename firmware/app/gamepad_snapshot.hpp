// What the gamepad's reader thread hands the control thread (through hal/rt/latest_value_mailbox.hpp): the pad's
// state as the mapping sees it, as one plain value. State, not events: button presses are counts, so the control
// thread sees a press even when it was released again before the next tick.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/gamepad_config.hpp"

namespace rmpwbc::app {

struct GamepadSnapshot {
  std::uint64_t sequence = 0;    // publications: advances at least every 10 ms while the reader runs
  std::int64_t published_ns = 0; // CLOCK_MONOTONIC of this publication: the control thread ages it
  std::uint32_t connection = 0;  // devices attached so far: a new number is a new device
  bool connected = false;
  std::array<double, kGamepadAxes> axes{};  // vx, vy, wz axes normalised to [-1, 1], before invert and scale
  bool deadman_held = false;
  // Presses (0 -> 1) of the connection's buttons since it was attached; an action's count sums its buttons.
  std::uint32_t deadman_presses = 0, step_presses = 0, stop_presses = 0, damp_presses = 0;
  std::uint64_t frames = 0;       // frames (reports) applied, all connections: an event arrived when it changes
  std::uint64_t faults = 0;       // garbage in the stream, unrecoverable drops, all connections
  std::uint64_t disconnects = 0;
  std::array<char, 48> name{};    // the device's name (or path), for the log
};

}  // namespace rmpwbc::app
