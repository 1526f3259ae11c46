// Motion capture over UDP: the bridge sends one 72-byte packet (mocap_packet.hpp) per sample to the robot's port.
// poll() is called once per control tick: it drains the socket (bounded), validates every datagram with
// MocapReceiver and keeps the newest valid sample. Loss detection is the caller's: sampleAgeNs() against a
// timeout. No allocation after open().
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/io/sensor_frame.hpp"
#include "hal/mocap/mocap_packet.hpp"

namespace rmpwbc::hal::mocap {

enum class MocapPollStatus : std::uint8_t {
  kNewSample = 0,
  kNothing,
  kInvalid,      // datagrams arrived, none valid: see receiver().lastError()
  kSocketError,
};
const char* toString(MocapPollStatus status);

class UdpMocapPort {
 public:
  UdpMocapPort() = default;
  UdpMocapPort(const UdpMocapPort&) = delete;
  UdpMocapPort& operator=(const UdpMocapPort&) = delete;
  ~UdpMocapPort();

  // Start-up: binds a UDP socket to `address:port` (IPv4 dotted quad; "127.0.0.1" for a bridge on the robot
  // computer). Returns an empty string on success, else a sentence naming the address and the failed step.
  std::string open(const std::string& address, int port, const MocapReceiverSettings& settings = {});
  void close();
  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }
  // The port actually bound (useful with port 0 in tests).
  [[nodiscard]] int boundPort() const { return bound_port_; }

  MocapPollStatus poll(std::int64_t now_ns, io::MocapSample& sample);
  // Waits at most `timeout_us` for a datagram (lockstep simulation).
  bool waitReadable(std::int64_t timeout_us) const;

  [[nodiscard]] std::int64_t sampleAgeNs(std::int64_t now_ns) const {
    return have_sample_ ? now_ns - last_sample_ns_ : INT64_MAX / 2;
  }
  [[nodiscard]] const MocapReceiver& receiver() const { return receiver_; }

 private:
  int fd_ = -1;
  int bound_port_ = 0;
  MocapReceiver receiver_;
  std::array<std::uint8_t, 128> buffer_{};
  bool have_sample_ = false;
  std::int64_t last_sample_ns_ = 0;
};

}  // namespace rmpwbc::hal::mocap
