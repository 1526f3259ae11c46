#include "hal/gamepad/gamepad_state.hpp"

#include <cmath>

namespace rmpwbc::hal::gamepad {

double normalizeAxis(std::int32_t value, const AxisRange& range) {
  if (range.minimum >= range.maximum) return 0.0;
  const double centre = 0.5 * (static_cast<double>(range.minimum) + static_cast<double>(range.maximum));
  const double half = 0.5 * (static_cast<double>(range.maximum) - static_cast<double>(range.minimum));
  double flat = range.flat < 0 ? 0.0 : static_cast<double>(range.flat);
  if (flat >= half) return 0.0;  // a flat zone over the whole range: the axis says nothing
  const double d = static_cast<double>(value) - centre;
  if (std::fabs(d) <= flat) return 0.0;
  const double v = (std::fabs(d) - flat) / (half - flat);
  const double clamped = v > 1.0 ? 1.0 : v;  // a value beyond the device's own range
  return d > 0.0 ? clamped : -clamped;
}

void GamepadState::clear() {
  for (int a = 0; a < kAxisCount; ++a) {
    const AxisRange& r = ranges_[static_cast<std::size_t>(a)];
    // The centre (rounded toward zero), so an axis not yet reported reads 0.
    values_[static_cast<std::size_t>(a)] =
        static_cast<std::int32_t>((static_cast<std::int64_t>(r.minimum) + static_cast<std::int64_t>(r.maximum)) / 2);
  }
  held_.reset();
  presses_.fill(0);
  last_sec_ = 0;
  last_usec_ = 0;
}

void GamepadState::apply(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync) {
  for (std::size_t i = 0; i < n; ++i) {
    const InputEventRecord& e = events[i];
    if (e.type == EV_ABS && validAxis(e.code)) {
      values_[e.code] = e.value;
      ++counters_.axis_events;
    } else if (e.type == EV_KEY && validKey(e.code)) {
      // 2 is the kernel's autorepeat of a held key: neither a press nor a release.
      if (e.value == 1) setKeyHeld(e.code, true);
      if (e.value == 0) setKeyHeld(e.code, false);
      ++counters_.key_events;
    } else {
      ++counters_.other_events;
    }
  }
  ++counters_.frames;
  last_sec_ = sync.sec;
  last_usec_ = sync.usec;
}

void GamepadState::setRange(int axis, const AxisRange& range) {
  if (validAxis(axis)) ranges_[static_cast<std::size_t>(axis)] = range;
}

void GamepadState::setAxisValue(int axis, std::int32_t value) {
  if (validAxis(axis)) values_[static_cast<std::size_t>(axis)] = value;
}

void GamepadState::setKeyHeld(int key, bool held) {
  if (!validKey(key)) return;
  const auto k = static_cast<std::size_t>(key);
  if (held && !held_[k]) ++presses_[k];
  held_[k] = held;
}

std::int32_t GamepadState::axisValue(int axis) const {
  return validAxis(axis) ? values_[static_cast<std::size_t>(axis)] : 0;
}

const AxisRange& GamepadState::range(int axis) const {
  static const AxisRange kNone{0, 0, 0, false};
  return validAxis(axis) ? ranges_[static_cast<std::size_t>(axis)] : kNone;
}

double GamepadState::axis(int axis) const {
  return validAxis(axis) ? normalizeAxis(values_[static_cast<std::size_t>(axis)], ranges_[static_cast<std::size_t>(axis)]) : 0.0;
}

bool GamepadState::held(int key) const { return validKey(key) && held_[static_cast<std::size_t>(key)]; }

std::uint32_t GamepadState::presses(int key) const {
  return validKey(key) ? presses_[static_cast<std::size_t>(key)] : 0;
}

}  // namespace rmpwbc::hal::gamepad
