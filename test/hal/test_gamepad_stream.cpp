// The gamepad's byte stream and state (hal/gamepad/): records, frames, partial and misaligned writes, garbage and
// resynchronisation, SYN_DROPPED, oversized frames, axis normalisation, event-code names.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hal/gamepad/gamepad_state.hpp"
#include "hal/gamepad/input_event_codes.hpp"
#include "hal/gamepad/input_event_stream.hpp"
#include "test/hal/gamepad_stream_writer.hpp"
#include "test/support/allocation_counter.hpp"

namespace rmpwbc::hal::gamepad {
namespace {

using test::Ev;
using test::StreamWriter;

// Collects the frames a stream hands over, and applies them to a state.
struct Collector : InputFrameHandler {
  void onFrame(const InputEventRecord* events, std::size_t n, const InputEventRecord& sync) override {
    frames.emplace_back(events, events + n);
    state.apply(events, n, sync);
  }
  void onDropped() override { ++dropped; }
  std::vector<std::vector<InputEventRecord>> frames;
  GamepadState state;
  int dropped = 0;
};

bool sameEvents(const std::vector<InputEventRecord>& a, const std::vector<InputEventRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].type != b[i].type || a[i].code != b[i].code || a[i].value != b[i].value || a[i].sec != b[i].sec ||
        a[i].usec != b[i].usec) {
      return false;
    }
  }
  return true;
}

// A pad session: sticks moving, the dead-man (BTN_TL) pressed and released, A pressed.
StreamWriter session(int frames) {
  StreamWriter w;
  for (int k = 0; k < frames; ++k) {
    const std::int64_t t = 4000 * k;
    const auto y = static_cast<std::int32_t>(-20000.0 * std::sin(0.01 * k));
    const auto x = static_cast<std::int32_t>(9000.0 * std::cos(0.013 * k));
    if (k % 50 == 10) {
      w.frame(t, {{EV_ABS, ABS_Y, y}, {EV_ABS, ABS_X, x}, {EV_KEY, BTN_TL, 1}});
    } else if (k % 50 == 40) {
      w.frame(t, {{EV_KEY, BTN_TL, 0}, {EV_MSC, MSC_SCAN, 0x90001}});
    } else {
      w.frame(t, {{EV_ABS, ABS_Y, y}, {EV_ABS, ABS_X, x}});
    }
  }
  return w;
}

TEST(InputEventStream, RecordsRoundTripAtTheKernelsSize) {
  EXPECT_EQ(kInputEventSize, 24u);  // x86-64: struct timeval (16) + type, code, value
  InputEventRecord r{1'700'000'123, 456'789, EV_ABS, ABS_RX, -32768};
  std::uint8_t bytes[kInputEventSize];
  encodeInputEvent(r, bytes);
  const InputEventRecord back = decodeInputEvent(bytes);
  EXPECT_EQ(back.sec, r.sec);
  EXPECT_EQ(back.usec, r.usec);
  EXPECT_EQ(back.type, r.type);
  EXPECT_EQ(back.code, r.code);
  EXPECT_EQ(back.value, r.value);
  EXPECT_TRUE(plausibleInputEvent(r));
}

TEST(InputEventStream, PlausibilityRejectsWhatTheKernelNeverSends) {
  const InputEventRecord good{1'700'000'000, 0, EV_KEY, BTN_SOUTH, 1};
  auto with = [&](auto change) {
    InputEventRecord r = good;
    change(r);
    return plausibleInputEvent(r);
  };
  EXPECT_TRUE(with([](auto&) {}));
  EXPECT_FALSE(with([](auto& r) { r.type = 0x1e; }));           // no such type
  EXPECT_FALSE(with([](auto& r) { r.type = 0x7fff; }));
  EXPECT_FALSE(with([](auto& r) { r.code = KEY_MAX + 1; }));
  EXPECT_FALSE(with([](auto& r) { r.value = 3; }));            // keys: 0, 1, 2
  EXPECT_FALSE(with([](auto& r) { r.usec = 1'000'000; }));
  EXPECT_FALSE(with([](auto& r) { r.usec = -1; }));
  EXPECT_FALSE(with([](auto& r) { r.sec = -5; }));
  EXPECT_FALSE(with([](auto& r) { r.sec = std::int64_t{1} << 50; }));
  EXPECT_FALSE(with([](auto& r) { r.type = EV_ABS; r.code = ABS_MAX + 1; }));
  EXPECT_FALSE(with([](auto& r) { r.type = EV_SYN; r.code = 4; r.value = 0; }));
  EXPECT_FALSE(with([](auto& r) { r.type = EV_SYN; r.code = SYN_REPORT; r.value = 7; }));
  EXPECT_TRUE(with([](auto& r) { r.type = EV_SYN; r.code = SYN_REPORT; r.value = 1; }));  // autorepeat's sync
  EXPECT_TRUE(with([](auto& r) { r.type = EV_ABS; r.code = ABS_Y; r.value = -2'000'000'000; }));
}

TEST(InputEventStream, EventsArriveAsWholeFramesAtSynReport) {
  StreamWriter w;
  w.frame(0, {{EV_ABS, ABS_Y, -32768}, {EV_KEY, BTN_TL, 1}});
  InputEventStream s;
  Collector c;
  // Everything but the SYN_REPORT: nothing yet.
  s.feed(w.bytes.data(), w.bytes.size() - kInputEventSize, c);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_FALSE(c.state.held(BTN_TL));
  s.feed(w.bytes.data() + w.bytes.size() - kInputEventSize, kInputEventSize, c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].size(), 2u);
  EXPECT_TRUE(c.state.held(BTN_TL));
  EXPECT_EQ(c.state.presses(BTN_TL), 1u);
  EXPECT_EQ(c.state.axis(ABS_Y), -1.0);
}

TEST(InputEventStream, PartialAndMisalignedWritesGiveTheSameFrames) {
  const StreamWriter w = session(600);
  InputEventStream whole;
  Collector expected;
  whole.feed(w.bytes.data(), w.bytes.size(), expected);
  ASSERT_EQ(expected.frames.size(), 600u);

  InputEventStream bytewise;
  Collector one;
  for (std::uint8_t b : w.bytes) bytewise.feed(&b, 1, one);
  ASSERT_EQ(one.frames.size(), 600u);

  const std::uint64_t seed = 7;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> piece(1, 97);  // never a multiple of the record size in step
  InputEventStream chunked;
  Collector pieces;
  for (std::size_t at = 0; at < w.bytes.size();) {
    const std::size_t drawn = piece(rng);
    const std::size_t n = std::min(drawn, w.bytes.size() - at);
    chunked.feed(w.bytes.data() + at, n, pieces);
    at += n;
  }
  ASSERT_EQ(pieces.frames.size(), 600u);
  for (std::size_t f = 0; f < 600; ++f) {
    EXPECT_TRUE(sameEvents(expected.frames[f], one.frames[f])) << "frame " << f;
    EXPECT_TRUE(sameEvents(expected.frames[f], pieces.frames[f])) << "frame " << f;
  }
  EXPECT_EQ(pieces.state.presses(BTN_TL), 12u);
  EXPECT_EQ(chunked.counters().garbage_bytes, 0u);
  EXPECT_EQ(chunked.pendingBytes(), 0u);
}

TEST(InputEventStream, GarbageBetweenFramesIsSkippedAndTheStreamResynchronises) {
  StreamWriter w;
  w.frame(0, {{EV_KEY, BTN_TL, 1}});
  w.raw({0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0xff, 0xff, 0x77, 0x13});  // 11 bytes of garbage
  w.frame(4000, {{EV_ABS, ABS_Y, -10000}});  // may be the tail of a cut frame: not applied
  w.frame(8000, {{EV_ABS, ABS_X, 5000}});
  w.frame(12000, {{EV_KEY, BTN_TL, 0}});
  InputEventStream s;
  Collector c;
  s.feed(w.bytes.data(), w.bytes.size(), c);
  ASSERT_EQ(c.frames.size(), 3u);  // before the garbage, and the two after the resynchronising one
  EXPECT_EQ(c.frames[1][0].code, ABS_X);
  EXPECT_EQ(c.state.axisValue(ABS_Y), 0);  // the frame right after the garbage was not applied
  EXPECT_FALSE(c.state.held(BTN_TL));
  EXPECT_EQ(s.counters().garbage_records, 1u);
  EXPECT_EQ(s.counters().garbage_bytes, 11u);
  EXPECT_EQ(s.counters().resyncs, 1u);
  EXPECT_TRUE(s.synchronised());
}

TEST(InputEventStream, GarbageInsideAFrameDropsTheWholeFrame) {
  StreamWriter w;
  w.frame(0, {{EV_ABS, ABS_Y, 100}});
  w.record(4000, EV_KEY, BTN_TL, 1);  // the start of a frame...
  w.raw({0x55, 0x66, 0x77});          // ...cut by garbage
  w.record(4000, EV_ABS, ABS_X, 3000);
  w.record(4000, EV_SYN, SYN_REPORT, 0);
  w.frame(8000, {{EV_ABS, ABS_RX, -3000}});
  InputEventStream s;
  Collector c;
  s.feed(w.bytes.data(), w.bytes.size(), c);
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_FALSE(c.state.held(BTN_TL));  // the press was in the cut frame
  EXPECT_EQ(c.state.axisValue(ABS_X), 0);
  EXPECT_EQ(c.state.axisValue(ABS_RX), -3000);
  EXPECT_GE(s.counters().discarded_frames, 1u);
}

TEST(InputEventStream, RandomGarbageNeverCrashesAndEveryByteIsAccountedFor) {
  const std::uint64_t seed = 11;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> piece(1, 300);
  InputEventStream s;
  Collector c;
  std::vector<std::uint8_t> junk(1 << 20);
  for (auto& b : junk) {
    const int drawn = byte(rng);
    b = static_cast<std::uint8_t>(drawn);
  }
  for (std::size_t at = 0; at < junk.size();) {
    const std::size_t drawn = piece(rng);
    const std::size_t n = std::min(drawn, junk.size() - at);
    s.feed(junk.data() + at, n, c);
    at += n;
  }
  const auto& k = s.counters();
  EXPECT_EQ(k.bytes, junk.size());
  EXPECT_EQ(k.records * kInputEventSize + k.garbage_bytes + s.pendingBytes(), junk.size());
  EXPECT_LT(s.pendingBytes(), kInputEventSize);
  EXPECT_EQ(c.frames.size(), 0u);  // random bytes never make a frame that is applied
  // And a clean stream afterwards is understood again.
  const StreamWriter w = session(10);
  s.feed(w.bytes.data(), w.bytes.size(), c);
  EXPECT_GE(c.frames.size(), 8u);
}

TEST(InputEventStream, SynDroppedSkipsToTheNextReportAndAsksForAReread) {
  StreamWriter w;
  w.frame(0, {{EV_ABS, ABS_Y, 100}});
  w.record(4000, EV_ABS, ABS_Y, 200);
  w.record(4000, EV_SYN, SYN_DROPPED, 0);
  w.record(4000, EV_ABS, ABS_Y, 300);  // partial: lost stretch
  w.record(4000, EV_SYN, SYN_REPORT, 0);
  w.frame(8000, {{EV_ABS, ABS_Y, 400}});
  InputEventStream s;
  Collector c;
  s.feed(w.bytes.data(), w.bytes.size(), c);
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(c.dropped, 1);
  EXPECT_EQ(c.state.axisValue(ABS_Y), 400);
  EXPECT_EQ(s.counters().syn_dropped, 1u);
}

TEST(InputEventStream, AnOversizedFrameIsDroppedWhole) {
  StreamWriter w;
  for (int i = 0; i < 70; ++i) w.record(0, EV_ABS, ABS_Y, i);
  w.record(0, EV_SYN, SYN_REPORT, 0);
  w.frame(4000, {{EV_ABS, ABS_X, 9}});
  InputEventStream s;
  Collector c;
  s.feed(w.bytes.data(), w.bytes.size(), c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.state.axisValue(ABS_Y), 0);
  EXPECT_EQ(c.state.axisValue(ABS_X), 9);
  EXPECT_EQ(s.counters().discarded_frames, 1u);
}

TEST(InputEventStream, CommitDoesNotAllocate) {
  if (!rmpwbc::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const StreamWriter w = session(2000);
  InputEventStream s;
  struct Counter : InputFrameHandler {
    void onFrame(const InputEventRecord*, std::size_t, const InputEventRecord&) override { ++frames; }
    void onDropped() override {}
    int frames = 0;
  } counter;
  rmpwbc::test::AllocationScope scope;
  s.feed(w.bytes.data(), w.bytes.size(), counter);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(counter.frames, 2000);
}

TEST(GamepadState, NormalisesWithTheRangeAndTheFlatZone) {
  const AxisRange stick{-32768, 32767, 128, true};
  EXPECT_EQ(normalizeAxis(-32768, stick), -1.0);
  EXPECT_EQ(normalizeAxis(32767, stick), 1.0);
  EXPECT_EQ(normalizeAxis(0, stick), 0.0);
  EXPECT_EQ(normalizeAxis(127, stick), 0.0);
  EXPECT_GT(normalizeAxis(200, stick), 0.0);
  EXPECT_NEAR(normalizeAxis(200, stick), (200.5 - 128) / (32767.5 - 128), 1e-15);
  // Continuous at the flat zone's edge, monotonic across the range.
  double previous = normalizeAxis(-32768, stick);
  for (std::int32_t v = -32768 + 7; v <= 32767; v += 7) {
    const double n = normalizeAxis(v, stick);
    EXPECT_GE(n, previous);
    EXPECT_LE(n - previous, 7.0 / (32767.5 - 128) + 1e-12);
    previous = n;
  }
  const AxisRange trigger{0, 255, 0, true};
  EXPECT_EQ(normalizeAxis(0, trigger), -1.0);
  EXPECT_EQ(normalizeAxis(255, trigger), 1.0);
  EXPECT_EQ(normalizeAxis(1000, trigger), 1.0);  // beyond the device's own range: clamped
  EXPECT_EQ(normalizeAxis(5, AxisRange{10, 10, 0, true}), 0.0);     // degenerate
  EXPECT_EQ(normalizeAxis(5, AxisRange{10, -10, 0, true}), 0.0);
  EXPECT_EQ(normalizeAxis(5, AxisRange{-10, 10, 50, true}), 0.0);   // flat over everything
}

TEST(GamepadState, PressesCountTransitionsAndAutorepeatIsNotAPress) {
  GamepadState s;
  s.clear();
  StreamWriter w;
  w.frame(0, {{EV_KEY, BTN_SOUTH, 1}});
  w.frame(1, {{EV_KEY, BTN_SOUTH, 2}});
  w.frame(2, {{EV_KEY, BTN_SOUTH, 2}});
  w.frame(3, {{EV_KEY, BTN_SOUTH, 0}});
  w.frame(4, {{EV_KEY, BTN_SOUTH, 1}, {EV_KEY, BTN_SOUTH, 0}});  // pressed and released within one report
  InputEventStream stream;
  Collector c;
  stream.feed(w.bytes.data(), w.bytes.size(), c);
  EXPECT_EQ(c.state.presses(BTN_SOUTH), 2u);
  EXPECT_FALSE(c.state.held(BTN_SOUTH));
  EXPECT_EQ(c.state.counters().key_events, 6u);
  // Out-of-range codes are ignored, not a crash.
  EXPECT_FALSE(c.state.held(-1));
  EXPECT_FALSE(c.state.held(100000));
  EXPECT_EQ(c.state.axis(-3), 0.0);
}

TEST(InputEventCodes, NamesAndNumbers) {
  EXPECT_EQ(parseEventCode("BTN_TL", CodeKind::kButton), BTN_TL);
  EXPECT_EQ(parseEventCode("BTN_A", CodeKind::kButton), BTN_SOUTH);
  EXPECT_EQ(parseEventCode("BTN_SELECT", CodeKind::kButton), 0x13a);
  EXPECT_EQ(parseEventCode("ABS_RX", CodeKind::kAxis), ABS_RX);
  EXPECT_EQ(parseEventCode("0x136", CodeKind::kButton), 0x136);
  EXPECT_EQ(parseEventCode("310", CodeKind::kButton), 310);
  EXPECT_EQ(parseEventCode("010", CodeKind::kButton), 10);  // decimal, not octal
  EXPECT_EQ(parseEventCode("ABS_RX", CodeKind::kButton), -1);
  EXPECT_EQ(parseEventCode("BTN_TL", CodeKind::kAxis), -1);
  EXPECT_EQ(parseEventCode("64", CodeKind::kAxis), -1);  // beyond ABS_MAX
  EXPECT_EQ(parseEventCode("-1", CodeKind::kAxis), -1);
  EXPECT_EQ(parseEventCode("", CodeKind::kAxis), -1);
  EXPECT_EQ(parseEventCode("3x", CodeKind::kAxis), -1);
  EXPECT_EQ(eventCodeName(BTN_SOUTH, CodeKind::kButton), "BTN_SOUTH");
  EXPECT_EQ(eventCodeName(ABS_Y, CodeKind::kAxis), "ABS_Y");
  EXPECT_EQ(eventCodeName(0x2c0, CodeKind::kButton), "0x2c0");
}

}  // namespace
}  // namespace rmpwbc::hal::gamepad
