// The Foxglove WebSocket protocol's messages as this server writes them and the client requests as it reads them
// (firmware/telemetry/foxglove_protocol.hpp), against the specification's field names and byte layout
// (github.com/foxglove/ws-protocol, docs/spec.md): every malformed request is refused with a reason, none throws.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "firmware/telemetry/foxglove_protocol.hpp"

namespace {

using namespace rmpwbc::telemetry::foxglove;
using Json = nlohmann::json;
using Kind = ClientRequest::Kind;

TEST(FoxgloveProtocol, TheSubprotocolIsChosenFromTheOfferedList) {
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(chooseSubprotocol("foxglove.sdk.v1"), "foxglove.sdk.v1");
  // Both offered (newer Foxglove clients): the one this server implements to the letter.
  EXPECT_EQ(chooseSubprotocol("foxglove.sdk.v1, foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(chooseSubprotocol(" chat ,\tfoxglove.sdk.v1 "), "foxglove.sdk.v1");
  EXPECT_EQ(chooseSubprotocol(""), "");
  EXPECT_EQ(chooseSubprotocol("chat, superchat"), "");
  EXPECT_EQ(chooseSubprotocol("Foxglove.WebSocket.v1"), "");  // tokens are case-sensitive
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v1x"), "");
  EXPECT_EQ(chooseSubprotocol(",,,"), "");
}

TEST(FoxgloveProtocol, ServerMessagesCarryTheSpecificationsFields) {
  const Json info = Json::parse(serverInfoJson("pat-firmware", "123"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "pat-firmware");
  EXPECT_TRUE(info["capabilities"].is_array() && info["capabilities"].empty());
  EXPECT_EQ(info["sessionId"], "123");

  const AdvertisedChannel channels[] = {{3, "/tf", "json", "foxglove.FrameTransforms", "{\"type\":\"object\"}", "jsonschema"}};
  const Json ad = Json::parse(advertiseJson(channels));
  EXPECT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 1u);
  const Json& c = ad["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "/tf");
  EXPECT_EQ(c["encoding"], "json");
  EXPECT_EQ(c["schemaName"], "foxglove.FrameTransforms");
  EXPECT_EQ(c["schema"], "{\"type\":\"object\"}");  // the schema as a string, not a nested object
  EXPECT_EQ(c["schemaEncoding"], "jsonschema");

  const Json st = Json::parse(statusJson(StatusLevel::kWarning, "careful"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_EQ(st["message"], "careful");
  // A client's invalid UTF-8 echoed in a status does not throw: replaced.
  const Json bad = Json::parse(statusJson(StatusLevel::kError, std::string("op '\xff\xfe'")));
  EXPECT_EQ(bad["level"], 2);
}

TEST(FoxgloveProtocol, MessageDataHeaderIsOpcodeThenLittleEndianIdAndTime) {
  const auto h = messageDataHeader(0x04030201u, 0x0c0b0a0908070605ull);
  const std::uint8_t expected[13] = {0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0a, 0x0b, 0x0c};
  for (std::size_t i = 0; i < 13; ++i) EXPECT_EQ(h[i], expected[i]) << i;
}

TEST(FoxgloveProtocol, SubscribeAndUnsubscribeAreRead) {
  const ClientRequest s = parseClientText(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":4294967295,"channelId":1}]})");
  ASSERT_EQ(s.kind, Kind::kSubscribe);
  EXPECT_TRUE(s.problems.empty());
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[0].id, 0u);
  EXPECT_EQ(s.subscriptions[0].channel_id, 3u);
  EXPECT_EQ(s.subscriptions[1].id, 4294967295u);
  const ClientRequest u = parseClientText(R"({"op":"unsubscribe","subscriptionIds":[0, 7]})");
  ASSERT_EQ(u.kind, Kind::kUnsubscribe);
  EXPECT_EQ(u.subscription_ids, (std::vector<std::uint32_t>{0, 7}));
  // Fields the specification does not define are ignored.
  EXPECT_EQ(parseClientText(R"({"op":"unsubscribe","subscriptionIds":[],"extra":1})").kind, Kind::kUnsubscribe);
}

TEST(FoxgloveProtocol, OtherOpsAreUnsupportedNotInvalid) {
  for (const char* text : {R"({"op":"getParameters","parameterNames":[]})", R"({"op":"advertise","channels":[]})",
                           R"({"op":"subscribeConnectionGraph"})"}) {
    const ClientRequest r = parseClientText(text);
    EXPECT_EQ(r.kind, Kind::kUnsupported) << text;
    EXPECT_TRUE(r.problems.empty()) << text;
  }
}

TEST(FoxgloveProtocol, MalformedRequestsComeBackWithAReason) {
  struct Case {
    std::string text;
    Kind kind;
    std::string problem;
  };
  const std::vector<Case> cases = {
      {"", Kind::kInvalid, "not a JSON text"},
      {"not json", Kind::kInvalid, "not a JSON text"},
      {"{\"op\":\"\xff\"}", Kind::kInvalid, "not a JSON text"},  // invalid UTF-8
      {"{\"op\":\"subscribe\"", Kind::kInvalid, "not a JSON text"},
      {"[1,2]", Kind::kInvalid, "not a JSON object"},
      {"\"subscribe\"", Kind::kInvalid, "not a JSON object"},
      {"{}", Kind::kInvalid, "no \"op\" string"},
      {R"({"op":5})", Kind::kInvalid, "no \"op\" string"},
      {R"({"op":"subscribe"})", Kind::kInvalid, "no \"subscriptions\" array"},
      {R"({"op":"subscribe","subscriptions":{}})", Kind::kInvalid, "no \"subscriptions\" array"},
      {R"({"op":"unsubscribe","subscriptionIds":"0"})", Kind::kInvalid, "no \"subscriptionIds\" array"},
      {R"({"op":"subscribe","subscriptions":[{"id":1.0,"channelId":1}]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"subscribe","subscriptions":[7]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})", Kind::kSubscribe, "is not {\"id\""},
      {R"({"op":"unsubscribe","subscriptionIds":[true]})", Kind::kUnsubscribe, "is not a subscription id"},
      {R"({"op":"unsubscribe","subscriptionIds":[18446744073709551615]})", Kind::kUnsubscribe, "is not a subscription id"},
  };
  for (const Case& c : cases) {
    const ClientRequest r = parseClientText(c.text);
    EXPECT_EQ(r.kind, c.kind) << c.text;
    ASSERT_FALSE(r.problems.empty()) << c.text;
    EXPECT_NE(r.problems[0].find(c.problem), std::string::npos) << c.text << " -> " << r.problems[0];
    EXPECT_TRUE(r.subscriptions.empty() && r.subscription_ids.empty()) << c.text;
  }
  // A bad item does not spoil the good ones beside it.
  const ClientRequest mixed = parseClientText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2},"x",{"id":3,"channelId":4}]})");
  EXPECT_EQ(mixed.subscriptions.size(), 2u);
  EXPECT_EQ(mixed.problems.size(), 1u);
}

TEST(FoxgloveProtocol, ARequestCannotAskForUnboundedWork) {
  std::string many = R"({"op":"unsubscribe","subscriptionIds":[)";
  for (std::size_t i = 0; i <= kMaxItemsPerRequest; ++i) {
    if (i != 0) many += ',';  // (not `(i ? "," : "") + to_string(i)`: GCC 12's -Wrestrict false positive)
    many += std::to_string(i);
  }
  many += "]}";
  const ClientRequest r = parseClientText(many);
  EXPECT_EQ(r.kind, Kind::kInvalid);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("more than 256"), std::string::npos) << r.problems[0];
}

TEST(FoxgloveProtocol, DeepNestingNeitherCrashesNorThrows) {
  // 64 KiB, the largest message a client may send, of nothing but nesting: the parser keeps its own stack.
  const std::size_t depth = 32 * 1024;
  const std::string arrays = std::string(depth, '[') + std::string(depth, ']');
  EXPECT_EQ(parseClientText(arrays).kind, Kind::kInvalid);
  std::string objects;
  for (int i = 0; i < 5000; ++i) objects += "{\"a\":";
  objects += "1" + std::string(5000, '}');
  EXPECT_EQ(parseClientText(objects).kind, Kind::kInvalid);
  EXPECT_EQ(parseClientText(std::string(depth, '[')).kind, Kind::kInvalid);  // unterminated
}

}  // namespace
