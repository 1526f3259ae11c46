// A channel's rate limit on the source's clock: admits a message at time t when t has reached the next slot, then
// moves the slot one period on from where it was due (not from t, so a 50 Hz channel fed at 500 Hz sends exactly
// every tenth message; a late message does not shift the ones after it). A clock that goes back (a new run) or a
// gap of more than a period starts the slots again from t.
#pragma once

#include <cmath>
#include <cstdint>

namespace rmpwbc::telemetry {

class RateGate {
 public:
  RateGate() = default;
  // rate_hz <= 0: never admits.
  explicit RateGate(double rate_hz)
      : period_ns_(rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / rate_hz)) : -1) {}

  bool admit(std::int64_t time_ns) {
    if (period_ns_ < 0) return false;
    if (started_ && time_ns >= next_ns_ - period_ns_ && time_ns < next_ns_) return false;
    if (!started_ || time_ns < next_ns_ - period_ns_ || time_ns - next_ns_ >= period_ns_) {
      next_ns_ = time_ns;  // first message, a clock that went back, or a gap: start again here
    }
    started_ = true;
    next_ns_ += period_ns_;
    return true;
  }
  // Forget the slots (e.g. when the last subscriber leaves): the next message is admitted.
  void reset() { started_ = false; }
  [[nodiscard]] std::int64_t periodNs() const { return period_ns_; }

 private:
  std::int64_t period_ns_ = -1;
  std::int64_t next_ns_ = 0;
  bool started_ = false;
};

}  // namespace rmpwbc::telemetry
