#include "firmware/telemetry/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace rmpwbc::telemetry::foxglove {
namespace {

using Json = nlohmann::json;

// Text from a client may hold invalid UTF-8; dump() would throw on it. Replaced (U+FFFD) instead.
std::string dumpJson(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A JSON number that is an integer in [0, 2^32): the protocol's ids.
bool readId(const Json& value, std::uint32_t& out) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > std::numeric_limits<std::uint32_t>::max()) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (v < 0 || v > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  return false;  // floats (even 1.0), strings, ...
}

// A short, printable excerpt of what the client sent, for the status sentence.
std::string excerpt(const Json& value) {
  std::string s = dumpJson(value);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

}  // namespace

std::string chooseSubprotocol(std::string_view offered) {
  bool sdk = false;
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    const std::string_view item = trim(offered.substr(0, comma));
    if (item == kSubprotocol) return std::string(kSubprotocol);
    if (item == kSdkSubprotocol) sdk = true;
    if (comma == std::string_view::npos) break;
    offered.remove_prefix(comma + 1);
  }
  return sdk ? std::string(kSdkSubprotocol) : std::string();
}

std::string serverInfoJson(std::string_view name, std::string_view session_id) {
  return dumpJson(Json{{"op", "serverInfo"},
                       {"name", name},
                       {"capabilities", Json::array()},
                       {"supportedEncodings", Json::array()},
                       {"metadata", Json::object()},
                       {"sessionId", session_id}});
}

std::string advertiseJson(std::span<const AdvertisedChannel> channels) {
  Json list = Json::array();
  for (const AdvertisedChannel& c : channels) {
    list.push_back(Json{{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", c.schema_encoding}});
  }
  return dumpJson(Json{{"op", "advertise"}, {"channels", list}});
}

std::string statusJson(StatusLevel level, std::string_view message) {
  return dumpJson(Json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::array<std::uint8_t, kMessageDataHeaderSize> messageDataHeader(std::uint32_t subscription_id,
                                                                   std::uint64_t timestamp_ns) {
  std::array<std::uint8_t, kMessageDataHeaderSize> h{};
  h[0] = kMessageDataOpcode;
  for (std::size_t i = 0; i < 4; ++i) h[1 + i] = static_cast<std::uint8_t>(subscription_id >> (8 * i));
  for (std::size_t i = 0; i < 8; ++i) h[5 + i] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
  return h;
}

ClientRequest parseClientText(std::string_view text) {
  ClientRequest r;
  // Not throwing: a parse error gives a discarded value. (nlohmann's parser keeps its own stack, so deep nesting
  // costs memory bounded by the message size, not the thread's stack; test_foxglove_protocol checks it.)
  const Json j = Json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) {
    r.problems.emplace_back("not a JSON text");
    return r;
  }
  if (!j.is_object()) {
    r.problems.emplace_back("not a JSON object (a request is {\"op\": ...})");
    return r;
  }
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) {
    r.problems.emplace_back("no \"op\" string");
    return r;
  }
  r.op = op->get<std::string>();
  auto list = [&](const char* field) -> const Json* {
    const auto it = j.find(field);
    if (it == j.end() || !it->is_array()) {
      r.problems.push_back(r.op + ": no \"" + field + "\" array");
      return nullptr;
    }
    if (it->size() > kMaxItemsPerRequest) {
      r.problems.push_back(r.op + ": " + std::to_string(it->size()) + " items, more than " +
                           std::to_string(kMaxItemsPerRequest) + " in one request");
      return nullptr;
    }
    return &*it;
  };
  if (r.op == "subscribe") {
    const Json* items = list("subscriptions");
    if (items == nullptr) return r;
    r.kind = ClientRequest::Kind::kSubscribe;
    for (const Json& item : *items) {
      Subscription s;
      const bool ok = item.is_object() && item.contains("id") && item.contains("channelId") &&
                      readId(item["id"], s.id) && readId(item["channelId"], s.channel_id);
      if (ok) {
        r.subscriptions.push_back(s);
      } else {
        r.problems.push_back("subscribe: " + excerpt(item) +
                             " is not {\"id\": <uint32>, \"channelId\": <uint32>}");
      }
    }
    return r;
  }
  if (r.op == "unsubscribe") {
    const Json* items = list("subscriptionIds");
    if (items == nullptr) return r;
    r.kind = ClientRequest::Kind::kUnsubscribe;
    for (const Json& item : *items) {
      std::uint32_t id = 0;
      if (readId(item, id)) {
        r.subscription_ids.push_back(id);
      } else {
        r.problems.push_back("unsubscribe: " + excerpt(item) + " is not a subscription id (uint32)");
      }
    }
    return r;
  }
  r.kind = ClientRequest::Kind::kUnsupported;
  return r;
}

}  // namespace rmpwbc::telemetry::foxglove
