#include "sim_host/hil/hil_gamepad_fifo.hpp"

#include <fcntl.h>
#include <linux/input-event-codes.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "hal/gamepad/input_event_stream.hpp"

namespace rmpwbc::sim {

HilGamepadFifo::HilGamepadFifo(std::string path) : path_(std::move(path)) {
  ::unlink(path_.c_str());
  if (::mkfifo(path_.c_str(), 0600) != 0) {
    throw std::runtime_error("--gamepad " + path_ + ": mkfifo: " + std::strerror(errno));
  }
  // Read and write: opening never blocks, and a writer is always there while the pad is plugged in.
  fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("--gamepad " + path_ + ": open: " + std::strerror(errno));
}

HilGamepadFifo::~HilGamepadFifo() { unplug(); }

void HilGamepadFifo::unplug() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

void HilGamepadFifo::write(const std::uint8_t* bytes, std::size_t n) {
  if (fd_ < 0) throw std::runtime_error("the gamepad is unplugged");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (n > 0) {
    const ssize_t w = ::write(fd_, bytes, n);
    if (w > 0) {
      bytes += w;
      n -= static_cast<std::size_t>(w);
      written_ += static_cast<std::uint64_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      throw std::runtime_error("--gamepad " + path_ + ": write: " + std::strerror(errno));
    }
    // Full: the firmware's reader has not taken the last reports yet.
    if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("--gamepad: the firmware does not read the pad");
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

void HilGamepadFifo::report(const std::vector<HilPadEvent>& events, double time) {
  // The kernel stamps every event of a report with one time; a plausible clock (seconds since 2023) plus the run's.
  const double whole = std::floor(time);
  hal::gamepad::InputEventRecord r;
  r.sec = 1'700'000'000 + static_cast<std::int64_t>(whole);
  r.usec = static_cast<std::int64_t>(std::llround((time - whole) * 1e6));
  if (r.usec >= 1'000'000) {
    ++r.sec;
    r.usec -= 1'000'000;
  }
  std::vector<std::uint8_t> bytes((events.size() + 1) * hal::gamepad::kInputEventSize);
  std::size_t at = 0;
  for (const HilPadEvent& e : events) {
    r.type = e.type;
    r.code = e.code;
    r.value = e.value;
    hal::gamepad::encodeInputEvent(r, bytes.data() + at);
    at += hal::gamepad::kInputEventSize;
  }
  r.type = EV_SYN;
  r.code = SYN_REPORT;
  r.value = 0;
  hal::gamepad::encodeInputEvent(r, bytes.data() + at);
  // Two writes, cut inside a record.
  const std::size_t cut = 7;
  write(bytes.data(), cut);
  write(bytes.data() + cut, bytes.size() - cut);
}

void HilGamepadFifo::garbage(int n, std::mt19937_64& rng) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(n));
  std::uniform_int_distribution<int> byte(0, 255);
  for (auto& b : bytes) {
    const int drawn = byte(rng);
    b = static_cast<std::uint8_t>(drawn);
  }
  write(bytes.data(), bytes.size());
}

}  // namespace rmpwbc::sim
