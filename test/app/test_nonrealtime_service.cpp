// pat-firmware's non-real-time thread owes the operator an answer even when it cannot keep up with the ticks: a
// slow log (here every record formatted into /dev/null) must not make the operator's socket deaf, or `pat-ctl stop`
// could not reach a robot whose log is behind. The control thread's side of a full ring is to drop and count.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <chrono>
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
  NonRealtimeService service(config, records, commands);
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

// `result <n>` reports what the control thread did with command n, from the tick records: with the log far behind,
// the record of the tick that took the command can be hundreds back in the ring, and the answer must not be
// "pending" for a command already handled (pat-sim hil asks once for `step`'s result and stops on anything else).
TEST(NonRealtimeService, AResultCountsEveryTickRecordAlreadyWrittenHoweverFarBehindTheLogIs) {
  const RobotConfig config = slowLogConfig("nrt-result-test");
  auto ring = std::make_unique<RecordRing>();  // 1024 records: too large for the stack
  RecordRing& records = *ring;
  CommandRing commands;
  NonRealtimeService service(config, records, commands);
  ASSERT_EQ(service.open(), "");

  // The control thread's part: a record per tick as fast as it can, and the operator's command answered in the
  // record of the tick that takes it.
  std::atomic<std::uint64_t> refused{0};
  std::atomic<bool> result_written{false};
  std::jthread producer([&](const std::stop_token& stop) {
    TickLogRecord r;
    bool carrying = false;  // r holds a command's result not yet in the ring
    OperatorMessage message;
    while (!stop.stop_requested()) {
      ++r.tick;
      if (!carrying && !result_written.load() && commands.pop(message)) {
        r.command = message.command;
        r.command_sequence = message.sequence;
        std::snprintf(r.command_result.data(), r.command_result.size(), "accepted");
        carrying = true;
      }
      if (!records.push(r)) {
        refused.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (carrying) {
        carrying = false;
        r.command = OperatorCommand::kNone;
        result_written.store(true);
      }
    }
  });
  service.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (refused.load() == 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_GT(refused.load(), 0u) << "the ring never filled: the premise of the test (a consumer behind) does not hold";

  std::string reply;
  ASSERT_TRUE(operatorRequest(config.operator_socket, "step", 2000, reply)) << reply;
  ASSERT_EQ(reply, "queued 1");
  while (!result_written.load() && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_TRUE(result_written.load()) << "the command never reached a tick record";
  ASSERT_TRUE(operatorRequest(config.operator_socket, "result 1", 2000, reply)) << reply;
  EXPECT_EQ(reply, "accepted");  // with one pass's 64 records taken before answering: "pending"
  producer.request_stop();
  producer.join();
  service.stop();
}

}  // namespace
}  // namespace rmpwbc::app
