#include "firmware/app/gamepad_teleop.hpp"

namespace rmpwbc::app {
namespace {

std::int64_t ticksFor(int ms, int period_us) {
  return (static_cast<std::int64_t>(ms) * 1000 + period_us - 1) / period_us;  // rounded up: never shorter
}

}  // namespace

const char* toString(TeleopState s) {
  switch (s) {
    case TeleopState::kNotConfigured: return "none";
    case TeleopState::kAbsent: return "absent";
    case TeleopState::kReleased: return "dead-man released";
    case TeleopState::kRearm: return "dead-man held since before a connection or loss (release and press it again)";
    case TeleopState::kCommanding: return "dead-man held (commanding)";
    case TeleopState::kStale: return "stale (no report from the reader)";
    case TeleopState::kSilent: return "silent (no event with the dead-man held)";
  }
  return "unknown";
}

const char* toString(TeleopLoss l) {
  switch (l) {
    case TeleopLoss::kNone: return "none";
    case TeleopLoss::kReleased: return "dead-man released";
    case TeleopLoss::kDisconnected: return "pad disconnected";
    case TeleopLoss::kFault: return "garbage in the pad's event stream";
    case TeleopLoss::kStale: return "pad stale";
    case TeleopLoss::kSilent: return "pad silent";
  }
  return "unknown";
}

void GamepadTeleop::configure(const GamepadConfig& config, const control::VelocityCommandLimits& limits, int period_us) {
  config_ = config;
  limits_ = limits;
  timeout_ns_ = static_cast<std::int64_t>(config.timeout_ms) * 1'000'000;
  silence_ticks_ = config.silence_ms > 0 ? ticksFor(config.silence_ms, period_us) : 0;
  out_ = GamepadTeleopOutput{};
  seen_ = false;
}

double GamepadTeleop::mapAxis(int axis, double normalised) const {
  const GamepadAxisConfig& a = config_.axes[static_cast<std::size_t>(axis)];
  // + 0.0: an inverted centred stick is -0.0, which the log and the status would print as "-0.000".
  const double v = (a.invert ? -normalised : normalised) * a.scale + 0.0;
  switch (axis) {
    case 0: return v >= 0.0 ? v * (limits_.max_vx_forward + limits_.deadband_linear)
                            : v * (limits_.max_vx_backward + limits_.deadband_linear);
    case 1: return v * (limits_.max_vy + limits_.deadband_linear);
    default: return v * (limits_.max_yaw_rate + limits_.deadband_yaw);
  }
}

const GamepadTeleopOutput& GamepadTeleop::update(const GamepadSnapshot& s, std::int64_t tick, std::int64_t now_ns) {
  const bool was_commanding = out_.commanding;
  out_ = GamepadTeleopOutput{};
  if (config_.kind == GamepadDeviceKind::kNone) return out_;
  if (!seen_) {
    // The first look: whatever the pad holds now is the baseline (nothing was pressed "this tick").
    seen_ = true;
    connection_ = s.connection;
    connected_ = false;
    faults_ = s.faults;
    frames_ = s.frames;
    last_event_tick_ = tick;
    deadman_baseline_ = s.deadman_presses;
    step_seen_ = s.step_presses;
    stop_seen_ = s.stop_presses;
    damp_seen_ = s.damp_presses;
  }
  // A reader that never published (sequence 0) is as stale as one that stopped.
  report_age_ns_ = now_ns - s.published_ns;
  const bool stale = s.sequence == 0 || report_age_ns_ > timeout_ns_;
  if (s.connection != connection_) {
    // A new device: its press counts start from what it holds at the attach; nothing held counts as a press.
    connection_ = s.connection;
    deadman_baseline_ = s.deadman_presses;
    step_seen_ = s.step_presses;
    stop_seen_ = s.stop_presses;
    damp_seen_ = s.damp_presses;
  }
  out_.connected_now = s.connected && !connected_;
  out_.disconnected_now = connected_ && !s.connected;
  connected_ = s.connected;
  if (s.faults != faults_) {
    faults_ = s.faults;
    out_.fault_now = true;
  }
  if (s.frames != frames_) {
    frames_ = s.frames;
    last_event_tick_ = tick;
  }
  const bool silent = silence_ticks_ > 0 && s.deadman_held && tick - last_event_tick_ > silence_ticks_;
  const bool armed = s.deadman_presses != deadman_baseline_;
  out_.commanding = s.connected && !stale && !silent && !out_.fault_now && s.deadman_held && armed;

  if (!s.connected) {
    out_.state = TeleopState::kAbsent;
  } else if (stale) {
    out_.state = TeleopState::kStale;
  } else if (silent) {
    out_.state = TeleopState::kSilent;
  } else if (out_.commanding) {
    out_.state = TeleopState::kCommanding;
  } else {
    out_.state = s.deadman_held ? TeleopState::kRearm : TeleopState::kReleased;
  }
  // Anything but a release must be followed by a fresh press of the dead-man before the pad commands again.
  if (out_.fault_now || stale || silent || out_.disconnected_now) deadman_baseline_ = s.deadman_presses;
  if (was_commanding && !out_.commanding) {
    out_.loss = !s.connected ? TeleopLoss::kDisconnected
                : out_.fault_now ? TeleopLoss::kFault
                : stale ? TeleopLoss::kStale
                : silent ? TeleopLoss::kSilent
                : TeleopLoss::kReleased;
  }
  out_.started = out_.commanding && !was_commanding;

  // Presses since the last tick (counts only grow within a connection). A stale snapshot repeats itself: no press.
  if (s.connected && !stale) {
    out_.step = s.step_presses != step_seen_ && out_.commanding;
    out_.stop = s.stop_presses != stop_seen_;
    out_.damp = s.damp_presses != damp_seen_;
    step_seen_ = s.step_presses;
    stop_seen_ = s.stop_presses;
    damp_seen_ = s.damp_presses;
  }
  if (out_.commanding) {
    out_.vx = mapAxis(0, s.axes[0]);
    out_.vy = mapAxis(1, s.axes[1]);
    out_.wz = mapAxis(2, s.axes[2]);
  }
  return out_;
}

}  // namespace rmpwbc::app
