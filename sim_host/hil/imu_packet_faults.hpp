// Faulty IMU packets as a broken sensor, cable or driver would put them on the serial line, for the hardware-in-
// the-loop server: the bytes go through the robot program's own framer and parser (hal/imu/mip_imu_parser.hpp).
// Each takes a well-formed packet from encodeImuSample() and changes it in place.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "hal/imu/mip_imu_parser.hpp"

namespace rmpwbc::sim {

// Breaks the Fletcher checksum (its last byte): line noise the parser must reject.
inline void breakImuChecksum(std::uint8_t* packet, std::size_t size) {
  if (size > 0) packet[size - 1] ^= 0x5A;
}

// Writes a NaN into the gyroscope's x field and recomputes the checksum: a packet that is well-formed on the
// wire (sync, lengths, checksum) and carries a value that is not a number, as a sensor with a failed internal
// filter may send it. Returns false if the packet is not the layout encodeMipImuPacket() writes.
inline bool putNanInImuGyroX(std::uint8_t* packet, std::size_t size) {
  // Layout: header (4), accelerometer field (2 + 12), gyroscope field (2 + 12: x first, big-endian float), ...
  constexpr std::size_t kGyroField = hal::imu::kMipHeaderSize + 14;
  constexpr std::size_t kGyroX = kGyroField + 2;
  if (size < kGyroX + 4 + hal::imu::kMipChecksumSize || packet[kGyroField + 1] != hal::imu::kMipScaledGyro) {
    return false;
  }
  const auto bits = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < 4; ++i) packet[kGyroX + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (24 - 8 * i));
  const std::uint16_t checksum = hal::imu::mipChecksum(packet, size - hal::imu::kMipChecksumSize);
  packet[size - 2] = static_cast<std::uint8_t>(checksum >> 8);
  packet[size - 1] = static_cast<std::uint8_t>(checksum);
  return true;
}

}  // namespace rmpwbc::sim
