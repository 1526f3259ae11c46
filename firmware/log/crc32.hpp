// CRC-32 as MCAP uses it (the zlib/PNG/Ethernet one: reflected polynomial 0xEDB88320, initial value and final
// XOR 0xFFFFFFFF), computed incrementally: crc = crc32Update(crc, bytes...) starting from kCrc32Init, then
// crc32Final(crc).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rmpwbc::log {

inline constexpr std::uint32_t kCrc32Init = 0xFFFFFFFFu;

std::uint32_t crc32Update(std::uint32_t state, const void* data, std::size_t size);
inline std::uint32_t crc32Final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline std::uint32_t crc32(const void* data, std::size_t size) { return crc32Final(crc32Update(kCrc32Init, data, size)); }

}  // namespace rmpwbc::log
