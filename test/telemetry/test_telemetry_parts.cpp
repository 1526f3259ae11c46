// The live view's small parts: a channel's rate on the source's clock (rate_gate.hpp), a client's bounded queue
// (send_queue.hpp), listen addresses (listen_address.hpp) and the status lines pat-ctl prints (telemetry_status.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "firmware/telemetry/listen_address.hpp"
#include "firmware/telemetry/rate_gate.hpp"
#include "firmware/telemetry/send_queue.hpp"
#include "firmware/telemetry/telemetry_status.hpp"

namespace {

using namespace rmpwbc::telemetry;

constexpr std::int64_t kTickNs = 2'000'000;  // Pat's 500 Hz

TEST(RateGate, A50HzChannelFedAt500HzSendsEveryTenthTick) {
  RateGate gate(50.0);
  int admitted = 0;
  for (std::int64_t tick = 0; tick < 5000; ++tick) {
    const bool a = gate.admit(tick * kTickNs);
    EXPECT_EQ(a, tick % 10 == 0) << tick;
    admitted += a ? 1 : 0;
  }
  EXPECT_EQ(admitted, 500);
}

TEST(RateGate, ARateThatDoesNotDivideTheTickRateKeepsItsAverage) {
  for (const double rate : {30.0, 7.0, 499.0, 0.5}) {
    RateGate gate(rate);
    int admitted = 0;
    const std::int64_t ticks = 50'000;  // 100 s
    for (std::int64_t tick = 0; tick < ticks; ++tick) admitted += gate.admit(tick * kTickNs) ? 1 : 0;
    const double expected = rate * 100.0;
    EXPECT_NEAR(admitted, expected, 0.01 * expected + 1) << rate;
  }
}

TEST(RateGate, EveryTickAt500HzAndNothingAtZero) {
  RateGate every(500.0), none(0.0), unset;
  for (std::int64_t tick = 0; tick < 100; ++tick) {
    EXPECT_TRUE(every.admit(tick * kTickNs));
    EXPECT_FALSE(none.admit(tick * kTickNs));
    EXPECT_FALSE(unset.admit(tick * kTickNs));
  }
}

TEST(RateGate, AClockThatGoesBackOrJumpsStartsAgain) {
  RateGate gate(10.0);  // 100 ms
  EXPECT_TRUE(gate.admit(1'000'000'000));
  EXPECT_FALSE(gate.admit(1'050'000'000));
  EXPECT_TRUE(gate.admit(10'000'000));     // a new run from 0
  EXPECT_FALSE(gate.admit(60'000'000));
  EXPECT_TRUE(gate.admit(110'000'000));
  EXPECT_TRUE(gate.admit(5'000'000'000));  // a gap of seconds: admitted, slots from here
  EXPECT_FALSE(gate.admit(5'099'000'000));
  EXPECT_TRUE(gate.admit(5'100'000'000));
  gate.reset();
  EXPECT_TRUE(gate.admit(5'110'000'000));  // after a reset the next message goes
}

OutgoingMessage ofSize(std::size_t bytes) { return OutgoingMessage::text(std::string(bytes, 'x')); }

TEST(SendQueue, BoundedInMessagesAndBytesDroppingAndCountingTheRest) {
  SendQueue q({/*max_messages=*/4, /*max_bytes=*/1000});
  EXPECT_TRUE(q.push(ofSize(100)));
  EXPECT_TRUE(q.push(ofSize(400)));
  EXPECT_TRUE(q.push(ofSize(500)));   // exactly 1000
  EXPECT_FALSE(q.push(ofSize(1)));    // one byte over
  EXPECT_EQ(q.bytes(), 1000u);
  EXPECT_EQ(q.messages(), 3u);
  EXPECT_EQ(q.dropped(), 1u);
  q.pop();
  EXPECT_EQ(q.bytes(), 900u);
  EXPECT_TRUE(q.push(ofSize(1)));
  EXPECT_TRUE(q.push(ofSize(1)));     // four messages, 902 bytes
  EXPECT_EQ(q.messages(), 4u);
  EXPECT_FALSE(q.push(ofSize(1)));    // a fifth: over the message bound, not the byte bound
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_FALSE(q.push(ofSize(5000)));  // larger than the bound on its own: never queued
  q.clear();
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0u);
  EXPECT_EQ(q.dropped(), 3u);  // a clear does not forget the drops
}

TEST(SendQueue, ADataMessageIsItsHeaderAndTheSharedPayload) {
  auto payload = std::make_shared<const std::string>(std::string(100, 'p'));
  const OutgoingMessage m = OutgoingMessage::data(7, 123, payload);
  EXPECT_TRUE(m.binary);
  EXPECT_EQ(m.size(), 113u);
  EXPECT_EQ(m.payload.get(), payload.get());  // shared between clients, not copied
  EXPECT_EQ(m.header[0], 0x01);
  EXPECT_EQ(m.header[1], 7);
}

TEST(ListenAddress, PortAloneOrAddressAndPortStrictly) {
  ListenAddress a;
  EXPECT_EQ(parseListenAddress("8765", a), "");
  EXPECT_EQ(a.address, "127.0.0.1");
  EXPECT_EQ(a.port, 8765);
  EXPECT_EQ(parseListenAddress("0", a), "");
  EXPECT_EQ(a.port, 0);
  EXPECT_EQ(parseListenAddress("0.0.0.0:9000", a), "");
  EXPECT_EQ(a.address, "0.0.0.0");
  EXPECT_EQ(a.port, 9000);
  for (const char* bad : {"", ":", "65536", "-1", "+80", "80 ", "0x50", "1e3", "localhost:80", "1.2.3:80",
                          "1.2.3.4.5:80", "256.0.0.1:80", "01.2.3.4:80", "::1:80", "127.0.0.1:", "123456"}) {
    ListenAddress untouched;
    untouched.port = 42;
    EXPECT_NE(parseListenAddress(bad, untouched), "") << bad;
    EXPECT_EQ(untouched.port, 42) << bad;  // nothing changed on an error
  }
  EXPECT_EQ(checkIpv4Address("10.0.0.2"), "");
  EXPECT_NE(checkIpv4Address("10.0.0"), "");
}

TEST(TelemetryStatus, OneLineForTheServerOnePerClientOnePerRecentEnd) {
  TelemetryStatus s;
  s.listening = true;
  s.address = "127.0.0.1";
  s.port = 8765;
  s.max_clients = 4;
  s.connections = 3;
  s.refused = 1;
  s.dropped = 12;
  s.clients.push_back({2, "127.0.0.1:5000", "foxglove.websocket.v1", 7, 100, 12, 3, 4096});
  s.recent.push_back({1, "127.0.0.1:4999", "disconnected: not reading", 5, 700});
  const std::string text = formatStatus(s);
  EXPECT_NE(text.find("live: listening ws://127.0.0.1:8765 (clients 1 of 4; connections 3, refused 1"), std::string::npos)
      << text;
  EXPECT_NE(text.find("live_client 2: 127.0.0.1:5000 foxglove.websocket.v1 subscriptions 7 sent 100 dropped 12 queued 3 (4.0 KiB)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("live_closed 1: 127.0.0.1:4999: disconnected: not reading (sent 5, dropped 700)"), std::string::npos)
      << text;
  EXPECT_EQ(formatStatus(TelemetryStatus{}), "live: not listening\n");
}

}  // namespace
