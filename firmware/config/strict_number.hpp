// Strict text-to-number conversion for start-up input (configuration files, command lines, JSON-free lists).
//
// Why not strtod/strtoull/stoi: they accept leading blanks, a '+' sign, hexadecimal ("0x10" is 16, also for
// strtod), "inf"/"nan", and strtoull wraps a negative input ("-1" becomes 2^64 - 1) and saturates on overflow.
// Every one of those silently turns a typo into a different value. These accept exactly a decimal number that
// uses the whole text: integers as [-]digits, reals as std::from_chars' general format (digits, '.', exponent),
// finite and in range (messages: "'x' is not a finite number", "'x' is not an integer", "'x' is out of range
// (min to max)"). They return an explanation instead of throwing, so each caller names the key or flag.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace rmpwbc::config {
namespace detail {
// "'<text>'<tail>", built by appending (GCC 12 reports a false -Wrestrict on "'" + std::string(...) + "...").
inline std::string quoted(std::string_view text, const char* tail) {
  std::string out = "'";
  out.append(text);
  out += '\'';
  out += tail;
  return out;
}
}  // namespace detail

// Parses a finite decimal real number that fills `text`. On failure returns nullopt and sets `why`.
inline std::optional<double> parseStrictDouble(std::string_view text, std::string& why) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  // from_chars accepts "inf", "nan" and (with chars_format::hex only) hex digits; general format excludes hex.
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end) {
    why = detail::quoted(text, " is not a finite number");
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    why = detail::quoted(text, " is not a finite number");
    return std::nullopt;
  }
  return value;
}

// Parses a decimal integer of type Int (signed or unsigned) that fills `text`, without wrap-around.
template <class Int>
std::optional<Int> parseStrictInteger(std::string_view text, std::string& why) {
  Int value{};
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value, 10);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end) {
    why = detail::quoted(text, " is not an integer");
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range) {
    why = detail::quoted(text, " is out of range (");
    why += std::to_string(std::numeric_limits<Int>::min());
    why += " to ";
    why += std::to_string(std::numeric_limits<Int>::max());
    why += ")";
    return std::nullopt;
  }
  return value;
}

}  // namespace rmpwbc::config
