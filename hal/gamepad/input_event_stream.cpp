#include "hal/gamepad/input_event_stream.hpp"

#include <cstring>

namespace rmpwbc::hal::gamepad {
namespace {

// The largest code of each event type the kernel defines (input-event-codes.h); -1: not a type.
int maxCode(std::uint16_t type) {
  switch (type) {
    case EV_SYN: return SYN_MAX;
    case EV_KEY: return KEY_MAX;
    case EV_REL: return REL_MAX;
    case EV_ABS: return ABS_MAX;
    case EV_MSC: return MSC_MAX;
    case EV_SW: return SW_MAX;
    case EV_LED: return LED_MAX;
    case EV_SND: return SND_MAX;
    case EV_REP: return REP_MAX;
    case EV_FF: return FF_MAX;
    case EV_PWR: return 0xffff;  // unused by the kernel; any code
    case EV_FF_STATUS: return FF_STATUS_MAX;
    default: return -1;
  }
}

// About 35,000 years of seconds: anything larger is not a clock (and rules out most misaligned windows, whose
// "seconds" would be made of a record's type, code and value bytes).
constexpr std::int64_t kMaxPlausibleSecond = std::int64_t{1} << 40;

}  // namespace

void encodeInputEvent(const InputEventRecord& record, std::uint8_t* out) {
  struct input_event e {};
  e.input_event_sec = static_cast<decltype(e.input_event_sec)>(record.sec);
  e.input_event_usec = static_cast<decltype(e.input_event_usec)>(record.usec);
  e.type = record.type;
  e.code = record.code;
  e.value = record.value;
  std::memcpy(out, &e, sizeof e);
}

InputEventRecord decodeInputEvent(const std::uint8_t* bytes) {
  struct input_event e {};
  std::memcpy(&e, bytes, sizeof e);
  InputEventRecord r;
  r.sec = static_cast<std::int64_t>(e.input_event_sec);
  r.usec = static_cast<std::int64_t>(e.input_event_usec);
  r.type = e.type;
  r.code = e.code;
  r.value = e.value;
  return r;
}

bool plausibleInputEvent(const InputEventRecord& r) {
  if (r.sec < 0 || r.sec >= kMaxPlausibleSecond || r.usec < 0 || r.usec >= 1'000'000) return false;
  const int max = maxCode(r.type);
  if (max < 0 || r.code > max) return false;
  if (r.type == EV_KEY) return r.value >= 0 && r.value <= 2;  // release, press, autorepeat
  if (r.type == EV_SYN) {
    if (r.code > SYN_DROPPED) return false;  // SYN_REPORT, SYN_CONFIG, SYN_MT_REPORT, SYN_DROPPED
    return r.value == 0 || r.value == 1;     // 1: the kernel's sync after an autorepeat
  }
  return true;
}

void InputEventStream::reset() {
  used_ = 0;
  frame_size_ = 0;
  frame_overflow_ = false;
  frame_consistent_ = true;
  sliding_ = false;
  mode_ = Mode::kSynchronised;
}

void InputEventStream::feed(const std::uint8_t* bytes, std::size_t n, InputFrameHandler& handler) {
  while (n > 0) {
    const std::size_t chunk = n < writableSize() ? n : writableSize();
    std::memcpy(writable(), bytes, chunk);
    commit(chunk, handler);
    bytes += chunk;
    n -= chunk;
  }
}

void InputEventStream::garbage() {
  // The frame collected so far cannot be trusted (its end is lost in the garbage).
  if (frame_size_ > 0) ++counters_.discarded_frames;
  frame_size_ = 0;
  frame_overflow_ = false;
  frame_consistent_ = true;
  mode_ = Mode::kResync;
}

void InputEventStream::commit(std::size_t n, InputFrameHandler& handler) {
  if (n > writableSize()) n = writableSize();  // a caller's mistake must not run past the buffer
  used_ += n;
  counters_.bytes += n;
  std::size_t pos = 0;
  while (used_ - pos >= kInputEventSize) {
    const InputEventRecord r = decodeInputEvent(buffer_.data() + pos);
    if (!plausibleInputEvent(r)) {
      if (!sliding_) {
        ++counters_.garbage_records;
        garbage();
      }
      sliding_ = true;
      ++counters_.garbage_bytes;
      ++pos;
      continue;
    }
    sliding_ = false;
    pos += kInputEventSize;
    ++counters_.records;
    take(r, handler);
  }
  // At most one record's bytes are left: move them to the front for the rest to follow.
  const std::size_t left = used_ - pos;
  if (left > 0 && pos > 0) std::memmove(buffer_.data(), buffer_.data() + pos, left);
  used_ = left;
}

void InputEventStream::take(const InputEventRecord& r, InputFrameHandler& handler) {
  if (frame_size_ == 0 && !frame_overflow_) {
    frame_consistent_ = true;
    frame_start_sec_ = r.sec;
    frame_start_usec_ = r.usec;
  } else if (r.sec != frame_start_sec_ || r.usec != frame_start_usec_) {
    frame_consistent_ = false;
  }
  const bool sync = r.type == EV_SYN && r.code == SYN_REPORT;
  if (r.type == EV_SYN && r.code == SYN_DROPPED) {
    ++counters_.syn_dropped;
    ++counters_.discarded_frames;
    frame_size_ = 0;
    frame_overflow_ = false;
    mode_ = Mode::kDropped;
    return;
  }
  if (!sync) {
    if (frame_size_ < frame_.size()) {
      frame_[frame_size_++] = r;
    } else {
      frame_overflow_ = true;
    }
    return;
  }
  switch (mode_) {
    case Mode::kSynchronised:
      if (frame_overflow_) {
        ++counters_.discarded_frames;
      } else {
        ++counters_.frames;
        handler.onFrame(frame_.data(), frame_size_, r);
      }
      break;
    case Mode::kResync:
      // The records check again; this frame may be the tail of one cut by the garbage, so it is not applied.
      // One that carries one timestamp throughout ends the resynchronisation: the next frame is applied.
      ++counters_.discarded_frames;
      if (frame_consistent_ && !frame_overflow_) {
        mode_ = Mode::kSynchronised;
        ++counters_.resyncs;
      }
      break;
    case Mode::kDropped:
      // The lost stretch ends here: the caller re-reads the device's state.
      mode_ = Mode::kSynchronised;
      handler.onDropped();
      break;
  }
  frame_size_ = 0;
  frame_overflow_ = false;
  frame_consistent_ = true;
}

}  // namespace rmpwbc::hal::gamepad
