#include "firmware/log/mcap_record_encoding.hpp"

#include "firmware/log/mcap_format.hpp"

namespace rmpwbc::log::mcap {
namespace {

template <int kBytes, typename T>
void putLittleEndian(std::string& out, T v) {
  char bytes[kBytes];
  for (int i = 0; i < kBytes; ++i) bytes[i] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFu);
  out.append(bytes, kBytes);
}

}  // namespace

void putU16(std::string& out, std::uint16_t v) { putLittleEndian<2>(out, v); }
void putU32(std::string& out, std::uint32_t v) { putLittleEndian<4>(out, v); }
void putU64(std::string& out, std::uint64_t v) { putLittleEndian<8>(out, v); }

void putString(std::string& out, std::string_view s) {
  putU32(out, static_cast<std::uint32_t>(s.size()));
  putRaw(out, s);
}

void patchU64(std::string& out, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
}

std::size_t beginRecord(std::string& out, std::uint8_t opcode) {
  const std::size_t start = out.size();
  putU8(out, opcode);
  putU64(out, 0);
  return start;
}

std::size_t endRecord(std::string& out, std::size_t record_start) {
  const std::size_t size = out.size() - record_start;
  patchU64(out, record_start + 1, size - kRecordPrefixSize);
  return size;
}

}  // namespace rmpwbc::log::mcap
