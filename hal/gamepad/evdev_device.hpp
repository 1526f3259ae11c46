// One input device file, opened non-blocking: a Linux evdev node (/dev/input/eventN) or anything else that
// delivers `struct input_event` records (a FIFO, a pipe, a socket: the tests' and the simulator's pads). The evdev
// queries (EVIOCGNAME, EVIOCGBIT, EVIOCGABS, EVIOCGKEY, EVIOCGRAB) answer "not an evdev device" on the others, and
// the reader then falls back on defaults. Removal: an unplugged evdev node makes read() fail with ENODEV (and poll
// report POLLHUP/POLLERR); a pipe whose writer closed reads EOF. Start-up and the reader's thread only: every call
// is a system call.
#pragma once

#include <bitset>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/gamepad/gamepad_state.hpp"

namespace rmpwbc::hal::gamepad {

enum class ReadStatus : std::uint8_t {
  kData,        // bytes were read
  kWouldBlock,  // nothing to read now
  kEndOfFile,   // the writer closed (a pipe or FIFO): the device is gone
  kRemoved,     // ENODEV: the evdev device was unplugged
  kError,       // another errno (kept in ReadResult::error)
};
const char* toString(ReadStatus s);

struct ReadResult {
  ReadStatus status = ReadStatus::kWouldBlock;
  std::size_t bytes = 0;
  int error = 0;
};

enum class GrabStatus : std::uint8_t {
  kGrabbed,     // EVIOCGRAB: only we get its events now
  kNotEvdev,    // not an input device (FIFO, pipe): nothing to grab
  kBusy,        // EBUSY: another process has grabbed it (we would receive nothing)
  kFailed,      // another errno
  kNotAsked,    // the configuration said not to grab
};
const char* toString(GrabStatus s);

class EvdevDevice {
 public:
  EvdevDevice() = default;
  ~EvdevDevice();
  EvdevDevice(const EvdevDevice&) = delete;
  EvdevDevice& operator=(const EvdevDevice&) = delete;
  EvdevDevice(EvdevDevice&& other) noexcept;
  EvdevDevice& operator=(EvdevDevice&& other) noexcept;

  // Opens `path` read-only, non-blocking, close-on-exec, and asks what it is. Returns an error sentence (naming
  // the path and errno, or that it is a regular file or a folder: never an input device), or empty.
  std::string open(const std::string& path);
  // Takes ownership of an open descriptor (made non-blocking), e.g. a pipe's read end in a test.
  void adopt(int fd, const std::string& label);
  void close();

  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  // EVIOCGVERSION answered: an evdev node.
  [[nodiscard]] bool isEvdev() const { return evdev_; }
  // EVIOCGNAME, or empty when not evdev.
  [[nodiscard]] const std::string& name() const { return name_; }
  // Capabilities (EVIOCGBIT); true for everything when not evdev (nothing is known, nothing is refused).
  [[nodiscard]] bool hasAxis(int code) const;
  [[nodiscard]] bool hasKey(int code) const;
  // EVIOCGABS: the axis's range, flat zone and current value; false when not evdev or not an axis of it.
  bool axisInfo(int code, AxisRange& range, std::int32_t& value) const;
  // EVIOCGKEY: the keys held now; false when not evdev.
  bool keysHeld(std::bitset<kKeyCount>& keys) const;
  GrabStatus grab();
  [[nodiscard]] bool grabbed() const { return grabbed_; }

  // One read(2) of at most `n` bytes.
  ReadResult read(std::uint8_t* buffer, std::size_t n);
  // poll(2) for up to `timeout_ms` (0: just ask). Returns >0 readable, 0 nothing, -1 hung up or failed (POLLHUP,
  // POLLERR, POLLNVAL without data to read).
  int wait(int timeout_ms) const;

 private:
  void query();

  int fd_ = -1;
  std::string path_;
  std::string name_;
  bool evdev_ = false;
  bool grabbed_ = false;
  std::bitset<ABS_CNT> axes_{};
  std::bitset<kKeyCount> keys_{};
};

// The event devices in `folder` (/dev/input) named event<N>, in the order of N.
std::vector<std::string> listEventDevices(const std::string& folder);

// Opens the first device in `folder` whose EVIOCGNAME is exactly `name`. Returns an error sentence listing what
// was there (names, or why a node could not be opened: permissions) when none matched, or empty.
std::string openEvdevByName(const std::string& name, const std::string& folder, EvdevDevice& device);

}  // namespace rmpwbc::hal::gamepad
