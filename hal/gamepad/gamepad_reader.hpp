// The gamepad reader: an input device (evdev_device.hpp: an evdev node, or any descriptor delivering
// `struct input_event` records), its byte stream cut into checked frames (input_event_stream.hpp) and the pad's
// state those frames describe (gamepad_state.hpp). poll() does a bounded amount of work: it reads at most
// `max_bytes` and returns, so a flood of events (a stuck axis, a malicious writer) never keeps its thread from its
// other duties; the rest is read on the next call. Removal (ENODEV, end of file, a hang-up, a read error) detaches
// the device and says so. After SYN_DROPPED the state is re-read from an evdev device (EVIOCGKEY, EVIOCGABS); a
// stream that cannot be re-read (not evdev) counts it as unrecoverable, and garbage counts as a stream fault: the
// state may be wrong, and the user of the reader must not trust a dead-man button through it.
// For the reader's own thread: every call may make system calls; no allocation after attach().
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/gamepad/evdev_device.hpp"
#include "hal/gamepad/gamepad_state.hpp"
#include "hal/gamepad/input_event_stream.hpp"

namespace rmpwbc::hal::gamepad {

enum class PollOutcome : std::uint8_t {
  kIdle,     // nothing was read
  kRead,     // bytes were read (whole frames applied, if any completed)
  kLimited,  // max_bytes were read and more may be waiting
  kRemoved,  // the device is gone (detached)
};

struct ReaderCounters {
  std::uint64_t attaches = 0;
  std::uint64_t removals = 0;           // devices that went away while attached
  std::uint64_t state_rereads = 0;      // after SYN_DROPPED, state re-read from the device
  std::uint64_t unrecovered_drops = 0;  // after SYN_DROPPED, a stream that could not be re-read
  std::uint64_t limited_polls = 0;      // polls that stopped at max_bytes
};

class GamepadReader final : private InputFrameHandler {
 public:
  // Takes an open device: resets the stream and the state, reads the axes' ranges and the current axes and keys
  // from an evdev device, and grabs it when asked (GrabStatus says how that went; kNotEvdev when not evdev).
  GrabStatus attach(EvdevDevice&& device, bool grab);
  void detach();
  [[nodiscard]] bool attached() const { return device_.isOpen(); }

  // Waits up to `timeout_ms` until the device has something to read (or is gone): poll(2).
  int wait(int timeout_ms) const { return device_.wait(timeout_ms); }
  // Reads and applies at most `max_bytes`. `removal` receives why the device went (kRemoved only).
  PollOutcome poll(std::size_t max_bytes, ReadStatus* removal = nullptr);

  [[nodiscard]] const EvdevDevice& device() const { return device_; }
  [[nodiscard]] const GamepadState& state() const { return state_; }
  [[nodiscard]] const InputEventStreamCounters& stream() const { return stream_.counters(); }
  [[nodiscard]] const ReaderCounters& counters() const { return counters_; }
  // Events the state may have missed or misread since attach: garbage in the stream, unrecovered drops.
  [[nodiscard]] std::uint64_t streamFaults() const {
    return stream_.counters().garbage_records + counters_.unrecovered_drops;
  }

 private:
  void onFrame(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync) override;
  void onDropped() override;
  void readDeviceState();

  EvdevDevice device_;
  InputEventStream stream_;
  GamepadState state_;
  ReaderCounters counters_{};
};

}  // namespace rmpwbc::hal::gamepad
