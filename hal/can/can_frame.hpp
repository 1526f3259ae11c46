// A classic CAN 2.0A data frame: 11-bit identifier, up to 8 data bytes. A plain value, copied freely.
#pragma once

#include <array>
#include <cstdint>

namespace rmpwbc::hal::can {

inline constexpr std::uint16_t kMaxStandardId = 0x7FF;  // 11 bits
inline constexpr std::uint8_t kMaxDataLength = 8;

struct CanFrame {
  std::uint16_t id = 0;                  // standard (11-bit) identifier
  std::uint8_t dlc = 0;                  // number of valid bytes in data, 0..8
  std::array<std::uint8_t, 8> data{};    // bytes past dlc are ignored (and kept zero by our encoders)
};

// A frame the bus can carry: 11-bit id and a length of at most 8.
constexpr bool isWellFormed(const CanFrame& frame) {
  return frame.id <= kMaxStandardId && frame.dlc <= kMaxDataLength;
}

constexpr bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.dlc != b.dlc) return false;
  for (std::uint8_t i = 0; i < a.dlc && i < kMaxDataLength; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace rmpwbc::hal::can
