// The messages of the Foxglove WebSocket protocol (foxglove.websocket.v1, https://github.com/foxglove/ws-protocol
// docs/spec.md) this server sends and the client requests it understands, as plain functions on text and bytes (no
// sockets here, so every case is a unit test):
//   server -> client, JSON text: serverInfo (no optional capability), advertise (jsonschema-encoded schemas), status
//                                (info / warning / error with a sentence);
//   server -> client, binary:    Message Data (opcode 0x01, uint32 subscription id, uint64 timestamp in ns, both
//                                little-endian, then the payload);
//   client -> server, JSON text: subscribe, unsubscribe. Every other op (parameters, services, client publishing,
//                                ...) belongs to a capability this server does not advertise: answered with a
//                                warning status, never a disconnect.
// Parsing never throws: a malformed request comes back as kInvalid with the reason for the client's status message.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rmpwbc::telemetry::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
// The name newer Foxglove clients offer first (the same messages): accepted when the client does not offer the one
// above.
inline constexpr std::string_view kSdkSubprotocol = "foxglove.sdk.v1";

// The subprotocol to answer a handshake with, from the client's Sec-WebSocket-Protocol header (a comma-separated
// list): foxglove.websocket.v1 if offered, else foxglove.sdk.v1 if offered, else empty (refuse the handshake).
std::string chooseSubprotocol(std::string_view offered);

enum class StatusLevel : std::uint8_t { kInfo = 0, kWarning = 1, kError = 2 };

struct AdvertisedChannel {
  std::uint32_t id = 0;
  std::string_view topic, encoding, schema_name, schema, schema_encoding;
};

std::string serverInfoJson(std::string_view name, std::string_view session_id);
std::string advertiseJson(std::span<const AdvertisedChannel> channels);
std::string statusJson(StatusLevel level, std::string_view message);

inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
inline constexpr std::size_t kMessageDataHeaderSize = 13;
// The 13 bytes before a Message Data payload.
std::array<std::uint8_t, kMessageDataHeaderSize> messageDataHeader(std::uint32_t subscription_id,
                                                                   std::uint64_t timestamp_ns);

struct Subscription {
  std::uint32_t id = 0;          // chosen by the client
  std::uint32_t channel_id = 0;  // an advertised channel's id
};

struct ClientRequest {
  enum class Kind : std::uint8_t {
    kSubscribe,    // subscriptions: the well-formed items; problems: one sentence per malformed item
    kUnsubscribe,  // subscription_ids; problems as above
    kUnsupported,  // op: a well-formed request of a capability this server does not offer
    kInvalid,      // problems[0]: why the text is not a request (not JSON, no op, wrong types, ...)
  };
  Kind kind = Kind::kInvalid;
  std::string op;
  std::vector<Subscription> subscriptions;
  std::vector<std::uint32_t> subscription_ids;
  std::vector<std::string> problems;
};

// A text message from the client. Items beyond kMaxItemsPerRequest are refused (one problem) rather than
// processed: a request cannot make the server do unbounded work.
inline constexpr std::size_t kMaxItemsPerRequest = 256;
ClientRequest parseClientText(std::string_view text);

}  // namespace rmpwbc::telemetry::foxglove
