// pat-firmware's non-real-time thread owes the operator an answer even when it cannot keep up with the ticks: a
// slow log (here every record formatted into /dev/null) must not make the operator's socket deaf, or `pat-ctl stop`
// could not reach a robot whose log is behind. The control thread's side of a full ring is to drop and count.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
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

TEST(NonRealtimeService, AnswersTheOperatorWhileRecordsArriveFasterThanItTakesThem) {
  RobotConfig config;
  config.operator_socket = "/tmp/rmpwbc-nrt-test-" + std::to_string(::getpid()) + ".sock";
  config.log_path = "/dev/null";  // the CSV log: every record formatted, nothing kept
  config.log_every_ticks = 1;
  config.loop_mode = LoopMode::kLockstep;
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

}  // namespace
}  // namespace rmpwbc::app
