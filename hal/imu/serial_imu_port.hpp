// The IMU on a serial port (the 3DM-GX5's UART, or a pseudo-terminal the simulator writes MIP packets to): raw
// termios 8N1 at the configured baud rate, non-blocking reads, MipFramer + parseMipImuPacket.
//
// poll() is called once per control tick: it drains what the port holds (bounded), parses every complete packet
// and keeps the newest valid sample. Loss detection is the caller's: sampleAgeNs() against a timeout. No
// allocation after open(); one read() per 256 bytes waiting.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/io/sensor_frame.hpp"
#include "hal/imu/mip_imu_parser.hpp"

namespace rmpwbc::hal::imu {

enum class ImuPollStatus : std::uint8_t {
  kNewSample = 0,  // at least one valid packet arrived; `sample` holds the newest
  kNothing,        // no complete packet this time
  kInvalid,        // packets arrived, none valid (checksum, range, ...): see lastError()
  kPortError,      // read() failed (device gone)
};
const char* toString(ImuPollStatus status);

// Baud rates a 3DM-GX5 supports; anything else is refused at start-up.
bool isSupportedBaudRate(int baud);

class SerialImuPort {
 public:
  SerialImuPort() = default;
  SerialImuPort(const SerialImuPort&) = delete;
  SerialImuPort& operator=(const SerialImuPort&) = delete;
  ~SerialImuPort();

  // Start-up: opens and configures the port. Returns an empty string on success, else a sentence naming the
  // device and the failed step.
  std::string open(const std::string& device, int baud, const MipImuSettings& settings = {});
  void close();
  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }

  ImuPollStatus poll(std::int64_t now_ns, io::ImuSample& sample);
  // Waits at most `timeout_us` for bytes to read (lockstep simulation: the sample of this tick is on its way).
  bool waitReadable(std::int64_t timeout_us) const;

  // Nanoseconds since the last valid sample (a large value before the first).
  [[nodiscard]] std::int64_t sampleAgeNs(std::int64_t now_ns) const {
    return have_sample_ ? now_ns - last_sample_ns_ : INT64_MAX / 2;
  }
  [[nodiscard]] std::uint64_t packets() const { return packets_; }
  [[nodiscard]] std::uint64_t rejectedPackets() const { return rejected_; }
  [[nodiscard]] std::uint64_t discardedBytes() const { return framer_.discardedBytes(); }
  [[nodiscard]] ImuParseError lastError() const { return last_error_; }

 private:
  int fd_ = -1;
  MipImuSettings settings_{};
  MipFramer framer_{};
  std::array<std::uint8_t, 256> buffer_{};
  bool have_sample_ = false;
  std::int64_t last_sample_ns_ = 0;
  std::uint64_t packets_ = 0;
  std::uint64_t rejected_ = 0;
  ImuParseError last_error_ = ImuParseError::kNone;
};

}  // namespace rmpwbc::hal::imu
