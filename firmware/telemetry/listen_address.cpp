#include "firmware/telemetry/listen_address.hpp"

#include <arpa/inet.h>

namespace rmpwbc::telemetry {
namespace {

// Built by appending: GCC 12 reports a false -Wrestrict on `"'" + std::string(...)` (its bug 105651).
std::string quoted(std::string_view text) {
  std::string s("'");
  s.append(text);
  s.push_back('\'');
  return s;
}

}  // namespace

std::string checkIpv4Address(std::string_view address) {
  const std::string text(address);
  in_addr parsed{};
  // inet_pton takes exactly four decimal parts 0..255 (no hex, octal or short forms, unlike inet_aton).
  if (text.empty() || ::inet_pton(AF_INET, text.c_str(), &parsed) != 1) {
    return quoted(text) + " is not an IPv4 address (dotted quad, e.g. 127.0.0.1)";
  }
  return {};
}

std::string parseListenAddress(std::string_view text, ListenAddress& out) {
  const std::size_t colon = text.rfind(':');
  const std::string_view port = colon == std::string_view::npos ? text : text.substr(colon + 1);
  ListenAddress result;
  if (colon != std::string_view::npos) {
    result.address = std::string(text.substr(0, colon));
    if (std::string e = checkIpv4Address(result.address); !e.empty()) return e;
  }
  if (port.empty() || port.size() > 5) return quoted(port) + " is not a port (0..65535)";
  int value = 0;
  for (const char c : port) {
    if (c < '0' || c > '9') return quoted(port) + " is not a port (0..65535)";
    value = value * 10 + (c - '0');
  }
  if (value > 65535) return quoted(port) + " is not a port (0..65535)";
  result.port = value;
  out = result;
  return {};
}

}  // namespace rmpwbc::telemetry
