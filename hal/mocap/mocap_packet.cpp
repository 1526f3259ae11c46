#include "hal/mocap/mocap_packet.hpp"

#include <bit>
#include <cmath>

namespace rmpwbc::hal::mocap {
namespace {

constexpr std::uint8_t kMagic[4] = {0x52, 0x4D, 0x43, 0x50};  // "RMCP"
constexpr std::size_t kCrcOffset = 68;

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable();

void putU64(std::uint64_t v, std::uint8_t* p) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t getU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
void putU32(std::uint32_t v, std::uint8_t* p) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t getU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

const char* toString(MocapParseError error) {
  switch (error) {
    case MocapParseError::kNone: return "ok";
    case MocapParseError::kWrongSize: return "datagram is not 72 bytes";
    case MocapParseError::kBadMagic: return "bad magic (expected RMCP)";
    case MocapParseError::kUnsupportedVersion: return "unsupported packet version";
    case MocapParseError::kReservedFlags: return "reserved flag bits set";
    case MocapParseError::kBadChecksum: return "CRC-32 mismatch";
    case MocapParseError::kNonFinite: return "non-finite position or velocity";
    case MocapParseError::kOutOfBounds: return "position or velocity beyond plausible bounds";
    case MocapParseError::kNotTracked: return "body not tracked by the mocap system";
    case MocapParseError::kWrongBody: return "packet for another body id";
    case MocapParseError::kStaleSequence: return "duplicate or out-of-order sequence number";
  }
  return "unknown mocap parse error";
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void encodeMocapPacket(const MocapPacket& packet, std::uint8_t* out) {
  for (int i = 0; i < 4; ++i) out[i] = kMagic[i];
  out[4] = kMocapVersion;
  out[5] = packet.flags;
  out[6] = static_cast<std::uint8_t>(packet.body_id);
  out[7] = static_cast<std::uint8_t>(packet.body_id >> 8);
  putU32(packet.sequence, out + 8);
  putU64(static_cast<std::uint64_t>(packet.sender_time_ns), out + 12);
  for (int i = 0; i < 3; ++i) {
    putU64(std::bit_cast<std::uint64_t>(packet.position[static_cast<std::size_t>(i)]), out + 20 + 8 * i);
    putU64(std::bit_cast<std::uint64_t>(packet.velocity[static_cast<std::size_t>(i)]), out + 44 + 8 * i);
  }
  putU32(crc32(out, kCrcOffset), out + kCrcOffset);
}

MocapParseError decodeMocapPacket(const std::uint8_t* data, std::size_t size, MocapPacket& packet) {
  if (data == nullptr || size != kMocapPacketSize) return MocapParseError::kWrongSize;
  for (int i = 0; i < 4; ++i) {
    if (data[i] != kMagic[i]) return MocapParseError::kBadMagic;
  }
  if (data[4] != kMocapVersion) return MocapParseError::kUnsupportedVersion;
  if (crc32(data, kCrcOffset) != getU32(data + kCrcOffset)) return MocapParseError::kBadChecksum;
  if ((data[5] & ~kMocapFlagTracked) != 0) return MocapParseError::kReservedFlags;
  packet.flags = data[5];
  packet.body_id = static_cast<std::uint16_t>(data[6] | (data[7] << 8));
  packet.sequence = getU32(data + 8);
  packet.sender_time_ns = static_cast<std::int64_t>(getU64(data + 12));
  for (std::size_t i = 0; i < 3; ++i) {
    packet.position[i] = std::bit_cast<double>(getU64(data + 20 + 8 * i));
    packet.velocity[i] = std::bit_cast<double>(getU64(data + 44 + 8 * i));
    if (!std::isfinite(packet.position[i]) || !std::isfinite(packet.velocity[i])) {
      return MocapParseError::kNonFinite;
    }
  }
  return MocapParseError::kNone;
}

MocapParseError MocapReceiver::receive(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_ns,
                                       io::MocapSample& sample) {
  MocapPacket packet;
  const MocapParseError error = decodeMocapPacket(data, size, packet);
  if (error != MocapParseError::kNone) return reject(error);
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::abs(packet.position[i]) > settings_.max_abs_position ||
        std::abs(packet.velocity[i]) > settings_.max_abs_velocity) {
      return reject(MocapParseError::kOutOfBounds);
    }
  }
  if (packet.body_id != settings_.body_id) return reject(MocapParseError::kWrongBody);
  if ((packet.flags & kMocapFlagTracked) == 0) return reject(MocapParseError::kNotTracked);
  if (have_sequence_) {
    // Serial-number arithmetic: a packet is newer if it is ahead by less than half the sequence space.
    const std::uint32_t ahead = packet.sequence - last_sequence_;
    if (ahead == 0 || ahead >= 0x80000000u) return reject(MocapParseError::kStaleSequence);
    lost_ += ahead - 1;
  }
  have_sequence_ = true;
  last_sequence_ = packet.sequence;
  last_sender_time_ns_ = packet.sender_time_ns;
  ++accepted_;
  last_error_ = MocapParseError::kNone;
  sample.position = Eigen::Vector3d(packet.position[0], packet.position[1], packet.position[2]);
  sample.velocity = Eigen::Vector3d(packet.velocity[0], packet.velocity[1], packet.velocity[2]);
  sample.timestamp_ns = receive_time_ns;
  sample.valid = true;
  return MocapParseError::kNone;
}

}  // namespace rmpwbc::hal::mocap
