#include "hal/can/candump_format.hpp"

namespace rmpwbc::hal::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::size_t kMaxInterfaceName = 15;  // IFNAMSIZ - 1

// Appends the decimal digits of value, left-padded with zeros to at least `width` digits.
std::size_t appendDecimal(char* out, std::uint64_t value, int width) {
  char digits[20];
  int count = 0;
  do {
    digits[count++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  std::size_t n = 0;
  for (int pad = count; pad < width; ++pad) out[n++] = '0';
  while (count > 0) out[n++] = digits[--count];
  return n;
}

}  // namespace

std::size_t formatCandumpLine(const CanFrame& frame, std::int64_t timestamp_ns, const char* interface_name,
                              CandumpLine& line) {
  if (!isWellFormed(frame) || timestamp_ns < 0 || interface_name == nullptr) return 0;
  std::size_t name_length = 0;
  while (interface_name[name_length] != '\0') {
    // Spaces or '#' would break the line's fields for the readers.
    if (interface_name[name_length] == ' ' || interface_name[name_length] == '#') return 0;
    if (++name_length > kMaxInterfaceName) return 0;
  }
  if (name_length == 0) return 0;

  char* out = line.data();
  std::size_t n = 0;
  const auto ns = static_cast<std::uint64_t>(timestamp_ns);
  out[n++] = '(';
  n += appendDecimal(out + n, ns / 1'000'000'000u, 10);  // candump pads seconds to 10 digits
  out[n++] = '.';
  n += appendDecimal(out + n, (ns % 1'000'000'000u) / 1000u, 6);
  out[n++] = ')';
  out[n++] = ' ';
  for (std::size_t i = 0; i < name_length; ++i) out[n++] = interface_name[i];
  out[n++] = ' ';
  out[n++] = kHex[(frame.id >> 8) & 0xF];
  out[n++] = kHex[(frame.id >> 4) & 0xF];
  out[n++] = kHex[frame.id & 0xF];
  out[n++] = '#';
  for (std::uint8_t i = 0; i < frame.dlc; ++i) {
    out[n++] = kHex[frame.data[i] >> 4];
    out[n++] = kHex[frame.data[i] & 0xF];
  }
  out[n++] = '\n';
  out[n] = '\0';
  return n;
}

}  // namespace rmpwbc::hal::can
