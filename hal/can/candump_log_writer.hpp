// A candump-format bus log file (candump_format.hpp), for replay with canplayer and reading with can-utils.
// Not for the real-time tick (it writes through stdio): the simulator taps its in-process bus with it
// (CandumpBusTap), and the firmware's non-real-time side can hand it the frames the tick queued, with their
// receive times (SocketCanTransport::lastReceiveTime).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/can/bus_tap.hpp"
#include "hal/can/can_frame.hpp"

namespace rmpwbc::hal::can {

class CandumpLogWriter {
 public:
  CandumpLogWriter() = default;
  CandumpLogWriter(const CandumpLogWriter&) = delete;
  CandumpLogWriter& operator=(const CandumpLogWriter&) = delete;
  ~CandumpLogWriter();

  // Creates (truncates) the file. interface_name is written on every line (canplayer maps it to a real
  // interface: `canplayer vcan0=can0 -I run.log`). Returns an empty string on success, else a sentence.
  std::string open(const std::string& path, const std::string& interface_name);
  // Appends one frame; false when the file is not open, the frame is malformed or the write failed.
  bool write(const CanFrame& frame, std::int64_t timestamp_ns);
  // Flushes and closes; false when a write or the close failed (disk full...), so the caller can tell the user.
  bool close();

  [[nodiscard]] bool isOpen() const { return file_ != nullptr; }
  [[nodiscard]] std::uint64_t framesWritten() const { return frames_written_; }

 private:
  std::FILE* file_ = nullptr;
  std::string interface_name_;
  std::uint64_t frames_written_ = 0;
  bool failed_ = false;
};

// Logs every frame of an in-process bus, stamped with the simulated time the owner advances (setTime). Start
// the times at 1 s or later (e.g. add the run's wall-clock start): log2asc takes a line in second 0 for the start
// of a new file and repeats its header.
class CandumpBusTap final : public BusTap {
 public:
  explicit CandumpBusTap(CandumpLogWriter& writer) : writer_(writer) {}
  void setTime(std::int64_t time_ns) { time_ns_ = time_ns; }
  void onFrame(const CanFrame& frame, BusSide /*sender*/) override { writer_.write(frame, time_ns_); }

 private:
  CandumpLogWriter& writer_;
  std::int64_t time_ns_ = 0;
};

}  // namespace rmpwbc::hal::can
