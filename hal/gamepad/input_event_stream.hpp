// Cuts a byte stream of the kernel's `struct input_event` records into frames (the events up to a SYN_REPORT, which
// the kernel delivers as one consistent state change), whatever delivers the bytes: an evdev node (whole records
// only), or a pipe, FIFO or socket (records split across reads, garbage, lost bytes).
//
// Robustness, because the reader must never crash, hang or act on a half-understood state:
//   * partial records are kept until the rest arrives (at most one record's bytes are carried over);
//   * every record is checked: a known event type, a code within that type's range, a key value of 0/1/2, a
//     SYN value of 0/1 (1: the kernel's autorepeat sync), a time with 0 <= usec < 1e6 and a plausible second;
//   * a record that fails is garbage: the frame being collected is dropped, and the stream resynchronises by
//     sliding one byte at a time until records check again; it then skips everything up to and including the
//     next SYN_REPORT whose frame is consistent (all its records carry one timestamp, as the kernel stamps a
//     frame), so no event is applied from a position that only happened to look like a record;
//   * SYN_DROPPED (the kernel's buffer overflowed) drops the frame and everything up to the next SYN_REPORT, and
//     then tells the handler the state must be re-read from the device (EVIOCGKEY, EVIOCGABS);
//   * a frame of more than kMaxFrameEvents events is dropped whole (counted) rather than applied in part.
// Bounded work: the caller reads into writable() at most its size and commits that; one commit handles at most
// kBufferBytes, with no allocation and no system call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <linux/input.h>

namespace rmpwbc::hal::gamepad {

// One decoded record (the platform's struct input_event, its time as two integers).
struct InputEventRecord {
  std::int64_t sec = 0;
  std::int64_t usec = 0;
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
};

inline constexpr std::size_t kInputEventSize = sizeof(struct input_event);  // 24 bytes on x86-64

// Encodes a record as the kernel would deliver it (tests, the simulator's and the bench's pad writers).
void encodeInputEvent(const InputEventRecord& record, std::uint8_t* out);
// Decodes kInputEventSize bytes (no checking).
InputEventRecord decodeInputEvent(const std::uint8_t* bytes);
// Whether a record could have come from the kernel (the checks above, without the frame's timestamp rule).
bool plausibleInputEvent(const InputEventRecord& record);

class InputFrameHandler {
 public:
  virtual ~InputFrameHandler() = default;
  // A complete, checked frame: its events without the closing SYN_REPORT (n may be 0: an empty report).
  virtual void onFrame(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync) = 0;
  // After SYN_DROPPED: events were lost; the device's state must be re-read.
  virtual void onDropped() = 0;
};

struct InputEventStreamCounters {
  std::uint64_t bytes = 0;             // committed
  std::uint64_t records = 0;           // checked records (SYN included)
  std::uint64_t frames = 0;            // frames handed to the handler
  std::uint64_t garbage_bytes = 0;     // bytes skipped while resynchronising
  std::uint64_t garbage_records = 0;   // times a record failed its check (each starts a resynchronisation)
  std::uint64_t discarded_frames = 0;  // frames dropped: after garbage, oversized, inconsistent, SYN_DROPPED
  std::uint64_t syn_dropped = 0;       // SYN_DROPPED records from the kernel
  std::uint64_t resyncs = 0;           // times the stream found its records again after garbage
};

class InputEventStream {
 public:
  static constexpr std::size_t kBufferBytes = 4096;
  static constexpr std::size_t kMaxFrameEvents = 64;  // a gamepad reports a few dozen at most

  // Where the next bytes go (read(2) into it); never empty.
  [[nodiscard]] std::uint8_t* writable() { return buffer_.data() + used_; }
  [[nodiscard]] std::size_t writableSize() const { return buffer_.size() - used_; }
  // Hands over `n` bytes written into writable() (n <= writableSize()); complete frames go to `handler`.
  void commit(std::size_t n, InputFrameHandler& handler);
  // Convenience for tests and writers: copies and commits `n` bytes in pieces.
  void feed(const std::uint8_t* bytes, std::size_t n, InputFrameHandler& handler);
  // A new device or a reopened one: forget partial records and frames; counters stay.
  void reset();

  [[nodiscard]] const InputEventStreamCounters& counters() const { return counters_; }
  [[nodiscard]] bool synchronised() const { return mode_ == Mode::kSynchronised; }
  // Bytes of an incomplete record waiting for the rest.
  [[nodiscard]] std::size_t pendingBytes() const { return used_; }

 private:
  enum class Mode : std::uint8_t {
    kSynchronised,  // frames are applied
    kResync,        // after garbage: records check again from here; waiting for a consistent SYN_REPORT
    kDropped,       // after SYN_DROPPED: waiting for the SYN_REPORT that ends the lost stretch
  };
  void take(const InputEventRecord& r, InputFrameHandler& handler);
  void garbage();

  std::array<std::uint8_t, kBufferBytes> buffer_{};
  std::size_t used_ = 0;
  std::array<InputEventRecord, kMaxFrameEvents> frame_{};
  std::size_t frame_size_ = 0;
  bool frame_overflow_ = false;
  bool frame_consistent_ = true;  // every record of the frame so far has the first one's timestamp
  std::int64_t frame_start_sec_ = 0, frame_start_usec_ = 0;
  bool sliding_ = false;          // inside a run of bytes that do not check as a record (across commits)
  Mode mode_ = Mode::kSynchronised;
  InputEventStreamCounters counters_{};
};

}  // namespace rmpwbc::hal::gamepad
