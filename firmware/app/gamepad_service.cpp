#include "firmware/app/gamepad_service.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "hal/gamepad/input_event_codes.hpp"
#include "hal/rt/periodic_timer.hpp"

namespace rmpwbc::app {
namespace {

using hal::gamepad::CodeKind;
using hal::gamepad::eventCodeName;

constexpr const char* kAxisRole[kGamepadAxes] = {"vx", "vy", "wz"};

// Concatenation without operator+ chains (GCC 12 warns falsely about them at -O2: -Wrestrict).
std::string join(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

std::uint32_t sumPresses(const hal::gamepad::GamepadState& s, const std::array<int, kGamepadButtonsPerAction>& keys) {
  std::uint32_t n = 0;
  for (int k : keys) {
    if (k != kNoButton) n += s.presses(k);
  }
  return n;
}

}  // namespace

GamepadService::GamepadService(GamepadConfig config) : config_(std::move(config)) {
  status_.configured = config_.kind != GamepadDeviceKind::kNone;
  status_.state = status_.configured ? "absent (not looked for yet)" : "none (gamepad.device = none)";
  next_ = status_;
}

GamepadService::~GamepadService() { stop(); }

void GamepadService::start() {
  if (config_.kind == GamepadDeviceKind::kNone || running_.load()) return;
  running_.store(true);
  thread_ = std::thread([this] { loop(); });
}

void GamepadService::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  reader_.detach();
}

void GamepadService::loop() {
  while (running_.load(std::memory_order_relaxed)) runOnce(kPollMs);
}

void GamepadService::runOnce(int wait_ms) {
  const std::int64_t now = hal::rt::MonotonicClock::nowNs();
  if (!reader_.attached()) {
    lookForDevice(now);
    // Absent: wait a poll period (the heartbeat goes on: the control thread sees "absent", not "stale").
    if (!reader_.attached() && wait_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
  } else {
    readDevice(wait_ms, now);
  }
  publish();
}

void GamepadService::setAbsent(const std::string& why) {
  next_.connected = false;
  next_.state = join({"absent (", why, ")"});
}

void GamepadService::lookForDevice(std::int64_t now_ns) {
  if (now_ns < next_attempt_ns_) return;
  next_attempt_ns_ = now_ns + std::int64_t{kRetryMs} * 1'000'000;
  hal::gamepad::EvdevDevice device;
  const std::string error = config_.kind == GamepadDeviceKind::kPath
                                ? device.open(config_.target)
                                : hal::gamepad::openEvdevByName(config_.target, folder_, device);
  if (!error.empty()) {
    setAbsent(error);
    return;
  }
  // An input device that cannot report what the mapping needs is the wrong device: say which code is missing.
  if (device.isEvdev()) {
    std::string missing;
    for (int a = 0; a < kGamepadAxes; ++a) {
      const int code = config_.axes[static_cast<std::size_t>(a)].code;
      if (!device.hasAxis(code)) missing += join({" ", eventCodeName(code, CodeKind::kAxis), " (", kAxisRole[a], ")"});
    }
    if (!device.hasKey(config_.deadman)) {
      missing += join({" ", eventCodeName(config_.deadman, CodeKind::kButton), " (dead-man)"});
    }
    if (!missing.empty()) {
      setAbsent(join({"'", device.name(), "' (", device.path(), ") lacks", missing}));
      return;
    }
  }
  const std::string path = device.path();
  const bool evdev = device.isEvdev();
  const std::string name = evdev ? device.name() : path;
  const hal::gamepad::GrabStatus grab = reader_.attach(std::move(device), config_.grab);
  if (config_.grab && grab == hal::gamepad::GrabStatus::kBusy) {
    reader_.detach();
    setAbsent(join({"'", name, "' (", path, ") is grabbed by another process: its events would not reach us"}));
    return;
  }
  if (!evdev) {
    // A FIFO or pipe with no writer reads end of file at once: nobody is there yet (not a connect-disconnect).
    hal::gamepad::ReadStatus why = hal::gamepad::ReadStatus::kData;
    if (reader_.poll(kPollBytes, &why) == hal::gamepad::PollOutcome::kRemoved) {
      setAbsent(join({path, ": ", hal::gamepad::toString(why)}));
      return;
    }
  }
  ++snapshot_.connection;
  snapshot_.connected = true;
  std::snprintf(snapshot_.name.data(), snapshot_.name.size(), "%s", name.c_str());
  next_.connected = true;
  next_.grab = grab;
  ++next_.connections;
  next_.state = evdev ? join({"connected '", name, "' (", path, "), ",
                               grab == hal::gamepad::GrabStatus::kGrabbed ? "grabbed" : hal::gamepad::toString(grab)})
                      : join({"connected ", path, " (not an evdev device: no name, nothing to grab)"});
}

void GamepadService::readDevice(int wait_ms, std::int64_t now_ns) {
  const int ready = reader_.wait(wait_ms);
  if (ready == 0) return;
  hal::gamepad::ReadStatus why = hal::gamepad::ReadStatus::kData;
  hal::gamepad::PollOutcome outcome = reader_.poll(kPollBytes, &why);
  if (ready < 0 && outcome == hal::gamepad::PollOutcome::kIdle) {
    // Hung up (POLLHUP/POLLERR) with nothing to read: gone, even if read() has not said so.
    reader_.detach();
    why = hal::gamepad::ReadStatus::kRemoved;
    outcome = hal::gamepad::PollOutcome::kRemoved;
  }
  if (outcome == hal::gamepad::PollOutcome::kRemoved) {
    snapshot_.connected = false;
    ++snapshot_.disconnects;
    next_attempt_ns_ = now_ns + std::int64_t{kRetryMs} * 1'000'000;
    ++next_.disconnects;
    next_.last_removal = hal::gamepad::toString(why);
    setAbsent(join({"removed: ", hal::gamepad::toString(why)}));
  }
}

void GamepadService::publish() {
  const hal::gamepad::GamepadState& s = reader_.state();
  const std::int64_t now = hal::rt::MonotonicClock::nowNs();
  if (reader_.attached() && snapshot_.connected) {
    for (int a = 0; a < kGamepadAxes; ++a) {
      snapshot_.axes[static_cast<std::size_t>(a)] = s.axis(config_.axes[static_cast<std::size_t>(a)].code);
    }
    snapshot_.deadman_held = s.held(config_.deadman);
    snapshot_.deadman_presses = s.presses(config_.deadman);
    snapshot_.step_presses = sumPresses(s, config_.step);
    snapshot_.stop_presses = sumPresses(s, config_.stop);
    snapshot_.damp_presses = sumPresses(s, config_.damp);
  } else {
    snapshot_.axes.fill(0.0);
    snapshot_.deadman_held = false;
  }
  snapshot_.frames = s.counters().frames;
  snapshot_.faults = reader_.streamFaults();
  ++snapshot_.sequence;
  snapshot_.published_ns = now;
  mailbox_.write(snapshot_);

  // The status is updated after the mailbox: whoever reads it (pat-ctl, the simulator waiting for the reader to
  // have taken its pad's events) knows that the control thread's next tick sees at least this.
  if (snapshot_.frames != frames_seen_) {
    frames_seen_ = snapshot_.frames;
    next_.last_event_ns = now;
  }
  const auto& k = reader_.stream();
  next_.frames = snapshot_.frames;
  next_.events = k.records;
  next_.bytes = k.bytes;
  next_.garbage_records = k.garbage_records;
  next_.garbage_bytes = k.garbage_bytes;
  next_.discarded_frames = k.discarded_frames;
  next_.unrecovered_drops = reader_.counters().unrecovered_drops;
  next_.limited_polls = reader_.counters().limited_polls;
  next_.publications = snapshot_.sequence;
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = next_;
}

GamepadReaderStatus GamepadService::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::string GamepadService::statusText(std::int64_t now_ns) const {
  const GamepadReaderStatus s = status();
  std::ostringstream out;
  out << "gamepad: " << s.state << "\n";
  if (!s.configured) return out.str();
  out << "gamepad_last_event: ";
  if (s.last_event_ns < 0) {
    out << "never\n";
  } else {
    char age[32];
    std::snprintf(age, sizeof age, "%.3f s ago", 1e-9 * static_cast<double>(now_ns - s.last_event_ns));
    out << age << "\n";
  }
  out << "gamepad_disconnects: " << s.disconnects << (s.last_removal.empty() ? std::string() : " (last: " + s.last_removal + ")")
      << "\n";
  out << "gamepad_garbage_records: " << s.garbage_records << " (bytes " << s.garbage_bytes << ", discarded frames "
      << s.discarded_frames << ", unrecovered drops " << s.unrecovered_drops << ")\n";
  out << "gamepad_bytes: " << s.bytes << "\n";
  out << "gamepad_reader: frames " << s.frames << ", events " << s.events << ", connections " << s.connections
      << ", limited polls " << s.limited_polls << ", publications " << s.publications << "\n";
  return out.str();
}

}  // namespace rmpwbc::app
