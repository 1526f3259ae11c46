// Names of the evdev event codes a gamepad mapping uses (the kernel's input-event-codes.h spells them), so that the
// robot configuration can say `gamepad.deadman = BTN_TL` instead of a number, and the status can print them back.
#pragma once

#include <cstdint>
#include <string>

namespace rmpwbc::hal::gamepad {

enum class CodeKind : std::uint8_t { kAxis, kButton };

// The code for a name of the kind ("ABS_Y", "BTN_TL", "BTN_A" as an alias of BTN_SOUTH), or a number written as
// decimal or 0x-hex within the kind's range (ABS: 0..ABS_MAX, buttons: 0..KEY_MAX). -1 when neither.
int parseEventCode(const std::string& text, CodeKind kind);

// The kernel's name of a code ("BTN_SOUTH"), or its number in hex ("0x2c0") when it has none in the table.
std::string eventCodeName(int code, CodeKind kind);

}  // namespace rmpwbc::hal::gamepad
