// The [gamepad] section of the robot configuration: which input device is the operator's pad, how its axes and
// buttons map onto the walking command and the lifecycle, and how a lost pad is handled. Parsed strictly with the
// rest of the robot configuration (robot_config.cpp); the defaults are a common Xbox-style pad on Linux (xpad).
#pragma once

#include <linux/input-event-codes.h>

#include <array>
#include <cstdint>
#include <string>

namespace rmpwbc::app {

enum class GamepadDeviceKind : std::uint8_t {
  kNone,  // no pad: pat-ctl only
  kPath,  // a path: /dev/input/eventN, or any file delivering struct input_event records (a FIFO in the tests)
  kName,  // name:<device name>: the first /dev/input/event* whose EVIOCGNAME is exactly that
};

// What the robot does when the pad is lost while it commands the velocity (dead-man held, in STEP): in every case
// the velocity goes to zero at once; kStop and kDamp then also stop or damp the robot.
enum class GamepadLossReaction : std::uint8_t { kStep, kStop, kDamp };

inline const char* toString(GamepadLossReaction r) {
  switch (r) {
    case GamepadLossReaction::kStep: return "step";
    case GamepadLossReaction::kStop: return "stop";
    case GamepadLossReaction::kDamp: return "damp";
  }
  return "unknown";
}

// One commanded axis: the pad's axis, its sign, and the fraction of the walking limit at full deflection.
struct GamepadAxisConfig {
  int code = ABS_Y;
  bool invert = true;
  double scale = 1.0;  // in [0, 1]
};

inline constexpr int kGamepadAxes = 3;          // vx, vy, wz
inline constexpr int kGamepadButtonsPerAction = 4;
inline constexpr int kNoButton = -1;

struct GamepadConfig {
  GamepadDeviceKind kind = GamepadDeviceKind::kNone;
  std::string target;                // the path, or the device name
  bool grab = true;                  // EVIOCGRAB: no other program (a console, a desktop) acts on the pad
  // The reader reports at least every 10 ms while the device is open and healthy (even when the pad sends nothing:
  // a held stick is silent); with no report for this long the control thread takes the pad as stale.
  int timeout_ms = 200;
  // With the dead-man held, no input event at all for this long means a silent pad (0: not checked).
  int silence_ms = 0;
  // vx (forward), vy (left), wz (turn left); Linux sticks: up and left are negative, hence the inversions.
  std::array<GamepadAxisConfig, kGamepadAxes> axes{{{ABS_Y, true, 1.0}, {ABS_X, true, 1.0}, {ABS_RX, true, 1.0}}};
  int deadman = BTN_TL;              // LB: velocity only while held
  std::array<int, kGamepadButtonsPerAction> step{BTN_SOUTH, kNoButton, kNoButton, kNoButton};  // A
  std::array<int, kGamepadButtonsPerAction> stop{BTN_EAST, kNoButton, kNoButton, kNoButton};   // B
  std::array<int, kGamepadButtonsPerAction> damp{BTN_SELECT, BTN_MODE, kNoButton, kNoButton};  // Back, Xbox
  GamepadLossReaction on_loss = GamepadLossReaction::kStep;
};

}  // namespace rmpwbc::app
