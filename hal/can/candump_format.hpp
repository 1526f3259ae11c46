// One frame as a line of can-utils' log format (`candump -l`, read by canplayer, log2asc, asc2log, ...):
//   (1436509052.249713) can0 044#2A366C2BBA
// the receive time in seconds with microseconds, the interface name, the 3-digit hexadecimal standard id, '#',
// and the data bytes in upper-case hexadecimal (nothing after '#' for an empty frame). Pure and allocation-free:
// it formats into a caller's fixed buffer, so a real-time side may format and a non-real-time side write.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.hpp"

namespace rmpwbc::hal::can {

// Longest line: "(" 20 digits "." 6 digits ") " + 15-character name + " " + "7FF#" + 16 hex + "\n" + NUL.
inline constexpr std::size_t kCandumpLineCapacity = 80;
using CandumpLine = std::array<char, kCandumpLineCapacity>;

// Writes the line (with its trailing newline, NUL-terminated) and returns its length without the NUL; 0 when the
// frame is malformed, the time negative, or the interface name empty or longer than 15 characters (a line
// canplayer could not parse is never produced).
std::size_t formatCandumpLine(const CanFrame& frame, std::int64_t timestamp_ns, const char* interface_name,
                              CandumpLine& line);

}  // namespace rmpwbc::hal::can
