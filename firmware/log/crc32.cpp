#include "firmware/log/crc32.hpp"

#include <array>

namespace rmpwbc::log {
namespace {

// Slicing by 8: table[k][b] is the CRC state after byte b followed by k zero bytes, so that eight input bytes
// cost eight table look-ups combined by XOR instead of eight dependent steps (about 4x the byte-wise speed; the
// writer checksums every chunk's uncompressed records).
using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr Tables makeTables() {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = t[0][t[k - 1][i] & 0xFFu] ^ (t[k - 1][i] >> 8);
  }
  return t;
}
constexpr Tables kTables = makeTables();

}  // namespace

std::uint32_t crc32Update(std::uint32_t state, const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  // Little-endian assembly of the words is written out byte by byte: no alignment or host-order assumption.
  while (size >= 8) {
    const std::uint32_t lo = state ^ (static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                                      static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24);
    state = kTables[7][lo & 0xFFu] ^ kTables[6][(lo >> 8) & 0xFFu] ^ kTables[5][(lo >> 16) & 0xFFu] ^
            kTables[4][lo >> 24] ^ kTables[3][p[4]] ^ kTables[2][p[5]] ^ kTables[1][p[6]] ^ kTables[0][p[7]];
    p += 8;
    size -= 8;
  }
  for (std::size_t i = 0; i < size; ++i) state = kTables[0][(state ^ p[i]) & 0xFFu] ^ (state >> 8);
  return state;
}

}  // namespace rmpwbc::log
