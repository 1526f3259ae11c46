#include "hal/gamepad/input_event_codes.hpp"

#include <linux/input-event-codes.h>

#include <cstdio>
#include <cstdlib>

namespace rmpwbc::hal::gamepad {
namespace {

struct Named {
  const char* name;
  int code;
};

// The axes and buttons gamepads and joysticks report (the kernel's gamepad and joystick ranges, the d-pad); the
// first name of a code is the one printed.
constexpr Named kAxes[] = {
    {"ABS_X", ABS_X},         {"ABS_Y", ABS_Y},         {"ABS_Z", ABS_Z},         {"ABS_RX", ABS_RX},
    {"ABS_RY", ABS_RY},       {"ABS_RZ", ABS_RZ},       {"ABS_THROTTLE", ABS_THROTTLE}, {"ABS_RUDDER", ABS_RUDDER},
    {"ABS_WHEEL", ABS_WHEEL}, {"ABS_GAS", ABS_GAS},     {"ABS_BRAKE", ABS_BRAKE}, {"ABS_HAT0X", ABS_HAT0X},
    {"ABS_HAT0Y", ABS_HAT0Y}, {"ABS_HAT1X", ABS_HAT1X}, {"ABS_HAT1Y", ABS_HAT1Y}, {"ABS_HAT2X", ABS_HAT2X},
    {"ABS_HAT2Y", ABS_HAT2Y}, {"ABS_HAT3X", ABS_HAT3X}, {"ABS_HAT3Y", ABS_HAT3Y},
};

constexpr Named kButtons[] = {
    {"BTN_SOUTH", BTN_SOUTH},     {"BTN_A", BTN_A},           {"BTN_EAST", BTN_EAST},     {"BTN_B", BTN_B},
    {"BTN_C", BTN_C},             {"BTN_NORTH", BTN_NORTH},   {"BTN_X", BTN_X},           {"BTN_WEST", BTN_WEST},
    {"BTN_Y", BTN_Y},             {"BTN_Z", BTN_Z},           {"BTN_TL", BTN_TL},         {"BTN_TR", BTN_TR},
    {"BTN_TL2", BTN_TL2},         {"BTN_TR2", BTN_TR2},       {"BTN_SELECT", BTN_SELECT}, {"BTN_START", BTN_START},
    {"BTN_MODE", BTN_MODE},       {"BTN_THUMBL", BTN_THUMBL}, {"BTN_THUMBR", BTN_THUMBR},
    {"BTN_TRIGGER", BTN_TRIGGER}, {"BTN_THUMB", BTN_THUMB},   {"BTN_THUMB2", BTN_THUMB2}, {"BTN_TOP", BTN_TOP},
    {"BTN_TOP2", BTN_TOP2},       {"BTN_PINKIE", BTN_PINKIE}, {"BTN_BASE", BTN_BASE},     {"BTN_BASE2", BTN_BASE2},
    {"BTN_BASE3", BTN_BASE3},     {"BTN_BASE4", BTN_BASE4},   {"BTN_BASE5", BTN_BASE5},   {"BTN_BASE6", BTN_BASE6},
    {"BTN_DPAD_UP", BTN_DPAD_UP}, {"BTN_DPAD_DOWN", BTN_DPAD_DOWN}, {"BTN_DPAD_LEFT", BTN_DPAD_LEFT},
    {"BTN_DPAD_RIGHT", BTN_DPAD_RIGHT},
};

template <std::size_t N>
int lookUp(const Named (&table)[N], const std::string& text) {
  for (const Named& n : table) {
    if (text == n.name) return n.code;
  }
  return -1;
}

}  // namespace

int parseEventCode(const std::string& text, CodeKind kind) {
  const int named = kind == CodeKind::kAxis ? lookUp(kAxes, text) : lookUp(kButtons, text);
  if (named >= 0) return named;
  // A number: decimal or 0x-hex (a leading 0 is not octal), nothing after it.
  if (text.empty() || text.size() > 8 || text[0] == '-' || text[0] == '+') return -1;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, hex ? 16 : 10);
  if (end != text.c_str() + text.size()) return -1;
  const long max = kind == CodeKind::kAxis ? ABS_MAX : KEY_MAX;
  return v >= 0 && v <= max ? static_cast<int>(v) : -1;
}

std::string eventCodeName(int code, CodeKind kind) {
  const auto name = [code](const auto& table) -> const char* {
    for (const Named& n : table) {
      if (n.code == code) return n.name;
    }
    return nullptr;
  };
  if (const char* n = kind == CodeKind::kAxis ? name(kAxes) : name(kButtons)) return n;
  char text[16];
  std::snprintf(text, sizeof text, "0x%x", static_cast<unsigned>(code));
  return text;
}

}  // namespace rmpwbc::hal::gamepad
