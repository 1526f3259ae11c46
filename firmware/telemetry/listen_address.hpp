// Where the telemetry server listens: an IPv4 address and a TCP port. Parsed from `[ADDR:]PORT` (pat-sim --live)
// or from the robot configuration's live.address and live.port, strictly: a decimal port in 0..65535 (0: the
// kernel picks a free one, which the server reports), a dotted-quad IPv4 address (default 127.0.0.1: loopback
// only; 0.0.0.0 serves every interface, which a robot should only do on a trusted network).
#pragma once

#include <string>
#include <string_view>

namespace rmpwbc::telemetry {

inline constexpr const char* kDefaultLiveAddress = "127.0.0.1";
inline constexpr int kDefaultLivePort = 8765;  // Foxglove's default for WebSocket connections

struct ListenAddress {
  std::string address = kDefaultLiveAddress;
  int port = kDefaultLivePort;
};

// Empty when `address` is a dotted-quad IPv4 address, else why not.
std::string checkIpv4Address(std::string_view address);
// "8765", "0", "127.0.0.1:8765", "0.0.0.0:9000". Returns an error sentence (empty on success).
std::string parseListenAddress(std::string_view text, ListenAddress& out);

}  // namespace rmpwbc::telemetry
