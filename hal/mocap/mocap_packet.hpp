// The motion-capture packet this project defines: one UDP datagram per sample from the mocap bridge (which
// talks to the vendor's SDK on another machine) to the robot. Fixed size, little-endian, protected by CRC-32.
//
//   offset size  field
//        0    4  magic "RMCP" (0x52 0x4D 0x43 0x50)
//        4    1  version = 1
//        5    1  flags: bit 0 = tracked (the mocap system sees the body); other bits must be 0
//        6    2  body id (u16)
//        8    4  sequence number (u32, +1 per packet, wraps)
//       12    8  sender timestamp (i64, ns, the bridge's clock)
//       20   24  position x, y, z (3 x f64, m, world frame)
//       44   24  velocity x, y, z (3 x f64, m/s, world frame)
//       68    4  CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init 0xFFFFFFFF, final xor 0xFFFFFFFF)
//                over bytes 0..67
//   total 72 bytes
//
// The receiver (MocapReceiver) checks everything and rejects, with a reason: wrong size, magic, version,
// reserved flag bits, CRC, non-finite values, values beyond plausible bounds, an untracked body, another body
// id, and duplicate or out-of-order sequence numbers (gaps are accepted and counted). No allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::hal::mocap {

inline constexpr std::size_t kMocapPacketSize = 72;
inline constexpr std::uint8_t kMocapVersion = 1;
inline constexpr std::uint8_t kMocapFlagTracked = 0x01;

struct MocapPacket {
  std::uint8_t flags = kMocapFlagTracked;
  std::uint16_t body_id = 0;
  std::uint32_t sequence = 0;
  std::int64_t sender_time_ns = 0;
  std::array<double, 3> position{};
  std::array<double, 3> velocity{};
};

enum class MocapParseError : std::uint8_t {
  kNone = 0,
  kWrongSize,
  kBadMagic,
  kUnsupportedVersion,
  kReservedFlags,
  kBadChecksum,
  kNonFinite,
  kOutOfBounds,
  kNotTracked,
  kWrongBody,
  kStaleSequence,   // duplicate or older than the last accepted packet
};
const char* toString(MocapParseError error);

std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

// Writes exactly kMocapPacketSize bytes.
void encodeMocapPacket(const MocapPacket& packet, std::uint8_t* out);
// Structural and value checks only (no sequence tracking).
MocapParseError decodeMocapPacket(const std::uint8_t* data, std::size_t size, MocapPacket& packet);

struct MocapReceiverSettings {
  std::uint16_t body_id = 0;
  double max_abs_position = 100.0;   // m; beyond this the packet is nonsense
  double max_abs_velocity = 20.0;    // m/s
};

class MocapReceiver {
 public:
  explicit MocapReceiver(const MocapReceiverSettings& settings = {}) : settings_(settings) {}

  // Validates one datagram; on success fills `sample` (valid, timestamp = receive_time_ns).
  MocapParseError receive(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_ns,
                          io::MocapSample& sample);

  [[nodiscard]] std::uint64_t accepted() const { return accepted_; }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_; }
  [[nodiscard]] std::uint64_t lostPackets() const { return lost_; }   // sum of sequence gaps
  [[nodiscard]] MocapParseError lastError() const { return last_error_; }
  [[nodiscard]] std::int64_t lastSenderTimeNs() const { return last_sender_time_ns_; }

 private:
  MocapParseError reject(MocapParseError error) {
    ++rejected_;
    last_error_ = error;
    return error;
  }

  MocapReceiverSettings settings_;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t lost_ = 0;
  std::int64_t last_sender_time_ns_ = 0;
  MocapParseError last_error_ = MocapParseError::kNone;
};

}  // namespace rmpwbc::hal::mocap
