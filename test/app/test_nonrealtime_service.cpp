// pat-firmware's non-real-time thread owes the operator an answer even when it cannot keep up with the ticks: a
// slow log (here every record formatted into /dev/null) must not make the operator's socket deaf, or `pat-ctl stop`
// could not reach a robot whose log is behind. The control thread's side of a full ring is to drop and count.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stop_token>
#include <string>
#include <thread>

#include "firmware/app/nonrealtime_service.hpp"
#include "firmware/app/operator_channel.hpp"
#include "firmware/app/robot_config.hpp"

namespace rmpwbc::app {
namespace {

// A lockstep robot's configuration whose log formats every record into /dev/null (nothing kept), so that the
// service is slower than a producer that pushes as fast as it can.
RobotConfig slowLogConfig(const std::string& name) {
  RobotConfig config;
  config.operator_socket = "/tmp/rmpwbc-" + name + "-" + std::to_string(::getpid()) + ".sock";
  config.log_path = "/dev/null";
  config.log_every_ticks = 1;
  config.loop_mode = LoopMode::kLockstep;
  return config;
}

TEST(NonRealtimeService, AnswersTheOperatorWhileRecordsArriveFasterThanItTakesThem) {
  const RobotConfig config = slowLogConfig("nrt-test");
  auto ring = std::make_unique<RecordRing>();  // 1024 records: too large for the stack
  RecordRing& records = *ring;
  CommandRing commands;
  CommandResultRing results;
  NonRealtimeService service(config, records, commands, results);
  ASSERT_EQ(service.open(), "");

  // A producer far faster than the consumer: the ring stays full and pushes are refused while the service runs.
  std::atomic<std::uint64_t> refused{0};
  std::jthread producer([&](const std::stop_token& stop) {  // stopped and joined on every way out of the test
    TickLogRecord r;
    while (!stop.stop_requested()) {
      ++r.tick;
      if (!records.push(r)) refused.fetch_add(1, std::memory_order_relaxed);
    }
  });
  service.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (refused.load() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_GT(refused.load(), 0u) << "the ring never filled: the premise of the test (a consumer behind) does not hold";

  const std::uint64_t refused_before = refused.load();
  for (int request = 0; request < 5; ++request) {
    std::string reply;
    ASSERT_TRUE(operatorRequest(config.operator_socket, "status", 2000, reply)) << "request " << request << ": " << reply;
    EXPECT_NE(reply.find("state: "), std::string::npos) << reply;
  }
  // Still behind while it answered: the answers did not wait for the ring to empty.
  EXPECT_GT(refused.load(), refused_before);
  producer.request_stop();
  producer.join();
  service.stop();
  EXPECT_GT(service.counters().records, 0u);
  EXPECT_EQ(service.counters().operator_requests, 5u);
  EXPECT_EQ(records.size(), 0u) << "stop() drains what is left";
}

// `result <n>` is answered from what the control thread hands back on the tick that takes the command, not from the
// tick records: here no record is ever written, and the answer is still there (from the records it was "pending"
// for as long as the log was behind them; pat-sim hil asks once for `step`'s result and stops on anything else).
TEST(NonRealtimeService, AResultComesFromTheControlThreadsHandBackNotFromTheLog) {
  const RobotConfig config = slowLogConfig("nrt-result-test");
  auto ring = std::make_unique<RecordRing>();
  CommandRing commands;
  CommandResultRing results;
  NonRealtimeService service(config, *ring, commands, results);
  ASSERT_EQ(service.open(), "");
  service.start();

  // The control thread's part, one command at a time: take it, answer it (or, with answer = false, lose the answer
  // as a full hand-back ring would).
  const auto take = [&](const std::string& text, bool answer = true) {
    OperatorMessage message;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!commands.pop(message) && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    ASSERT_NE(message.sequence, 0u) << "no command reached the control thread's queue";
    if (!answer) return;
    CommandResult result;
    result.sequence = message.sequence;
    result.command = message.command;
    std::snprintf(result.text.data(), result.text.size(), "%s", text.c_str());
    ASSERT_TRUE(results.push(result));
  };
  const auto ask = [&](const std::string& request) {
    std::string reply;
    EXPECT_TRUE(operatorRequest(config.operator_socket, request, 2000, reply)) << request << ": " << reply;
    return reply;
  };

  ASSERT_EQ(ask("step"), "queued 1");
  EXPECT_EQ(ask("result 1"), "pending") << "not taken yet";
  take("accepted");
  EXPECT_EQ(ask("result 1"), "accepted");
  EXPECT_EQ(service.counters().records, 0u) << "no tick record was needed for the answer";
  EXPECT_EQ(ask("result 2"), "error: no command 2");
  EXPECT_EQ(ask("result 0"), "error: no command 0");

  // A lost answer is told apart from one not yet given and from one too old to be kept.
  ASSERT_EQ(ask("hold"), "queued 2");
  take("", false);
  ASSERT_EQ(ask("hold"), "queued 3");
  take("refused: already holding");
  EXPECT_EQ(ask("result 3"), "refused: already holding");
  EXPECT_EQ(ask("result 2").rfind("error: result of command 2 lost", 0), 0u) << ask("result 2");
  for (int n = 4; n <= 70; ++n) {
    ASSERT_EQ(ask("hold"), "queued " + std::to_string(n));
    take("accepted " + std::to_string(n));
  }
  EXPECT_EQ(ask("result 70"), "accepted 70");
  EXPECT_EQ(ask("result 7"), "accepted 7") << "the last 64 are kept";
  EXPECT_EQ(ask("result 6"), "error: result of command 6 no longer kept (only the last 64)");
  service.stop();
}

// `status` shows the newest tick the control thread has handed over, not the last one the log has taken: with the
// log behind, the robot's state and a command's effect show at once. In one reply, the tick is ahead of the count of
// records the log has taken (ticks are numbered by the records pushed, so from the log alone the two are equal).
TEST(NonRealtimeService, StatusShowsTheNewestTickWhileTheLogIsBehind) {
  const RobotConfig config = slowLogConfig("nrt-status-test");
  auto ring = std::make_unique<RecordRing>();
  RecordRing& records = *ring;
  CommandRing commands;
  CommandResultRing results;
  NonRealtimeService service(config, records, commands, results);
  ASSERT_EQ(service.open(), "");
  std::atomic<std::uint64_t> refused{0};
  std::jthread producer([&](const std::stop_token& stop) {
    TickLogRecord r;
    r.tick = 1;
    while (!stop.stop_requested()) {
      if (records.push(r)) ++r.tick;
      else refused.fetch_add(1, std::memory_order_relaxed);
    }
  });
  service.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (refused.load() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_GT(refused.load(), 0u) << "the ring never filled: the premise of the test (a consumer behind) does not hold";
  while (service.counters().records == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_GT(service.counters().records, 0u) << "the log took nothing";

  std::string reply;
  ASSERT_TRUE(operatorRequest(config.operator_socket, "status", 2000, reply)) << reply;
  const auto number_after = [&](const std::string& key) {
    const std::size_t at = reply.find("\n" + key);
    return at == std::string::npos ? 0ull : std::strtoull(reply.c_str() + at + 1 + key.size(), nullptr, 10);
  };
  const unsigned long long tick = number_after("tick: ");
  const unsigned long long taken = number_after("log_records: ");
  EXPECT_GT(taken, 0u) << reply;
  EXPECT_GT(tick, taken) << "status shows the log's position, not the newest tick\n" << reply;
  producer.request_stop();
  producer.join();
  service.stop();
}

}  // namespace
}  // namespace rmpwbc::app
