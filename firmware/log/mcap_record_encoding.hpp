// Encoding of MCAP records into a byte buffer (std::string): little-endian integers, u32-length-prefixed strings,
// and records whose u64 content length is patched once their content is complete. The writer appends records to
// its chunk buffer and to a scratch buffer with these; nothing here does I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rmpwbc::log::mcap {

inline void putU8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void putU16(std::string& out, std::uint16_t v);
void putU32(std::string& out, std::uint32_t v);
void putU64(std::string& out, std::uint64_t v);
// MCAP's String and length-prefixed bytes: u32 length, then the bytes.
void putString(std::string& out, std::string_view s);
inline void putRaw(std::string& out, std::string_view s) { out.append(s.data(), s.size()); }
// Overwrites 8 bytes at `at` with v (little-endian).
void patchU64(std::string& out, std::size_t at, std::uint64_t v);

// beginRecord appends the opcode and a placeholder length and returns where the record starts; endRecord patches
// the length from what was appended since and returns the record's whole size (prefix included).
std::size_t beginRecord(std::string& out, std::uint8_t opcode);
std::size_t endRecord(std::string& out, std::size_t record_start);

}  // namespace rmpwbc::log::mcap
