// What the gamepad means, decided on the control thread once per tick from the reader's latest snapshot
// (gamepad_snapshot.hpp). Pure: no allocation, no system call (the caller passes the clock).
//
// Two clocks, for two different failures. Whether the reader is alive is a matter of wall time: its snapshot carries
// the CLOCK_MONOTONIC time it was published, and one older than gamepad.timeout_ms is stale (against a lockstep
// simulator, which runs faster or slower than real time, ticks would make a busy machine look like a dead reader).
// What the pad did is a matter of the robot's time: events, presses and silence are counted in ticks, so a lockstep
// run (the simulator writes the pad's events at simulated times and waits for the reader to take them) decides on
// the same ticks every time.
//
// The pad commands a velocity only while all of these hold:
//   * it is connected, and its reader published within gamepad.timeout_ms of wall time (a reader that stopped
//     reporting is stale: the pad's last state cannot be trusted, however harmless it looked);
//   * its stream had no fault (garbage, an unrecoverable drop) since the dead-man was pressed;
//   * with gamepad.silence_ms set, some event arrived within it (a wireless pad whose link is lost keeps its last
//     state until the driver notices, which for Bluetooth can take seconds);
//   * the dead-man is held, and was pressed after the pad connected and after the last loss: a button held through
//     a reconnection, a fault or a stale stretch is not the operator's intent, so it must be released and pressed
//     again.
// Anything else is zero velocity at once, never the last command. The tick the pad stops commanding, loss() says
// why (released, disconnected, fault, stale, silent), and the program applies gamepad.on_loss for the losses.
//
// Axis mapping: value = normalised axis (x -1 if inverted) x scale; full deflection is the walking limit plus the
// deadband, so that after the shaper's deadband (velocity_command.hpp) the stick's travel spans exactly zero to the
// limit. Forward and backward use their own limits.
#pragma once

#include <cstdint>

#include "firmware/app/gamepad_config.hpp"
#include "firmware/app/gamepad_snapshot.hpp"
#include "firmware/control/velocity_command.hpp"

namespace rmpwbc::app {

enum class TeleopState : std::uint8_t {
  kNotConfigured,  // gamepad.device = none
  kAbsent,         // no device
  kReleased,       // connected, dead-man not held: zero velocity
  kRearm,          // dead-man held but not pressed since the pad connected or was lost: release and press again
  kCommanding,     // dead-man held: the pad's velocity
  kStale,          // connected, but the reader has not reported for gamepad.timeout_ms
  kSilent,         // dead-man held, no event for gamepad.silence_ms
};
const char* toString(TeleopState s);

enum class TeleopLoss : std::uint8_t { kNone, kReleased, kDisconnected, kFault, kStale, kSilent };
const char* toString(TeleopLoss l);

struct GamepadTeleopOutput {
  TeleopState state = TeleopState::kNotConfigured;
  bool commanding = false;
  double vx = 0.0, vy = 0.0, wz = 0.0;  // m/s, m/s, rad/s: the request while commanding, else 0
  // This tick: the pad started commanding / stopped (and why) / connected / disconnected / had a stream fault.
  bool started = false;
  TeleopLoss loss = TeleopLoss::kNone;
  bool connected_now = false, disconnected_now = false, fault_now = false;
  // Button presses this tick. Stop and damp count whatever the dead-man; step only while commanding (starting to
  // move needs the enabling button).
  bool step = false, stop = false, damp = false;
};

class GamepadTeleop {
 public:
  // Start-up: the mapping, the walking limits (the axes' full scale) and the tick period.
  void configure(const GamepadConfig& config, const control::VelocityCommandLimits& limits, int period_us);
  // One tick: `snapshot` is the latest from the mailbox, `tick` the robot's tick, `now_ns` CLOCK_MONOTONIC.
  const GamepadTeleopOutput& update(const GamepadSnapshot& snapshot, std::int64_t tick, std::int64_t now_ns);
  [[nodiscard]] const GamepadTeleopOutput& output() const { return out_; }
  // Age of the reader's latest snapshot (ns, wall) and ticks since the pad's last event (for the log and status).
  [[nodiscard]] std::int64_t reportAgeNs() const { return report_age_ns_; }
  [[nodiscard]] std::int64_t ticksSinceEvent(std::int64_t tick) const { return tick - last_event_tick_; }
  [[nodiscard]] double timeoutSeconds() const { return 1e-3 * config_.timeout_ms; }
  [[nodiscard]] std::int64_t silenceTicks() const { return silence_ticks_; }

 private:
  [[nodiscard]] double mapAxis(int axis, double normalised) const;

  GamepadConfig config_{};
  control::VelocityCommandLimits limits_{};
  std::int64_t timeout_ns_ = 200'000'000;
  std::int64_t silence_ticks_ = 0;
  std::int64_t report_age_ns_ = 0;
  GamepadTeleopOutput out_{};
  bool seen_ = false;                 // a first snapshot has been taken
  std::uint32_t connection_ = 0;
  bool connected_ = false;
  std::uint64_t faults_ = 0;
  std::uint64_t frames_ = 0;
  std::int64_t last_event_tick_ = 0;
  std::uint32_t deadman_baseline_ = 0;  // the dead-man's press count at the last loss (or connection)
  std::uint32_t step_seen_ = 0, stop_seen_ = 0, damp_seen_ = 0;
};

}  // namespace rmpwbc::app
