// The walking command's and the gamepad's events as the control thread saw them ("gamepad: dead-man released:
// zero velocity, stepping in place"), numbered and kept in a short fixed history that travels with the tick record,
// so the non-real-time side prints each once (`teleop: tick N: ...`) and the log shows on which tick it happened,
// like the lifecycle's transitions. No allocation: fixed buffers, snprintf.
#pragma once

#include <array>
#include <cstdarg>
#include <cstdint>
#include <cstdio>

namespace rmpwbc::app {

inline constexpr std::size_t kTeleopEventTextSize = 160;
inline constexpr std::size_t kTeleopEventHistory = 8;

struct TeleopEvent {
  std::uint32_t number = 0;  // 1, 2, ...
  std::int64_t tick = 0;
  std::array<char, kTeleopEventTextSize> text{};
};

class TeleopEventLog {
 public:
  // printf-style; a text longer than the buffer is cut.
  __attribute__((format(printf, 3, 4))) void add(std::int64_t tick, const char* format, ...) {
    TeleopEvent& e = history_[count_ % kTeleopEventHistory];
    e.number = count_ + 1;
    e.tick = tick;
    va_list args;
    va_start(args, format);
    if (std::vsnprintf(e.text.data(), e.text.size(), format, args) < 0) e.text[0] = '\0';
    va_end(args);
    ++count_;
  }
  [[nodiscard]] std::uint32_t count() const { return count_; }
  [[nodiscard]] const std::array<TeleopEvent, kTeleopEventHistory>& history() const { return history_; }

 private:
  std::uint32_t count_ = 0;
  std::array<TeleopEvent, kTeleopEventHistory> history_{};
};

}  // namespace rmpwbc::app
