// pat-firmware's MPC thread (firmware/app/mpc_worker.hpp) in Pat's closed loop: requests cross to the worker thread
// and results come back through the lock-free rings, exchanged as PatRobot::exchangeMpc does in lockstep (wait for
// a result that is due). The run must be the inline run bit for bit: the worker's MPC sees the same requests in the
// same order. Also the test ThreadSanitizer runs over the control thread / MPC thread hand-off (make tsan-test).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "firmware/app/mpc_worker.hpp"
#include "firmware/control/locomotion_config_file.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"

namespace {

using namespace rmpwbc;

constexpr int kTicks = 600;  // 1.2 s: standing, the step command at 0.1 s, the first steps

std::vector<sim::Pat::ConfigVector> run(bool on_worker_thread, std::uint64_t& requests) {
  const control::LocomotionConfig config = control::loadLocomotionConfig(RMPWBC_SOURCE_DIR "/sim_host/config/pat.cfg");
  auto controller = std::make_unique<sim::PatController>();
  EXPECT_EQ(controller->setConfig(config), nullptr);
  auto worker = std::make_unique<app::MpcWorker<mpc::kDefaultHorizon>>();
  if (on_worker_thread) {
    controller->setMpcExecution(control::MpcExecution::kExternal);
    worker->configure(config.mpc, config.srb);
    hal::rt::RealtimeSettings settings;  // no priority, no CPU: an ordinary thread here
    settings.fifo_priority = 0;
    worker->start(settings, std::chrono::microseconds(50));
  }
  auto s = sim::makePatSimulation(sim::standingConfiguration({}), 1);
  std::vector<sim::Pat::ConfigVector> q;
  bool commanded = false;
  s->run(*controller, kTicks, [&](const sim::PatSimulation& simulation, const control::TickRecord&) {
    if (on_worker_thread) {
      if (const auto* request = controller->newMpcRequest()) {
        EXPECT_TRUE(worker->post(*request));
      }
      control::MpcResult result;
      while (worker->take(result)) controller->offerMpcResult(result);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (controller->mpcResultAwaited()) {
        if (worker->take(result)) {
          EXPECT_TRUE(controller->offerMpcResult(result));
          continue;
        }
        if (std::chrono::steady_clock::now() > deadline) {
          ADD_FAILURE() << "the MPC thread did not answer within 10 s";
          return false;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
    if (!commanded && simulation.time() >= 0.1) {
      controller->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    q.push_back(simulation.q());
    return true;
  });
  worker->stop();
  requests = controller->status().mpc_sequence;
  EXPECT_EQ(controller->status().mpc_late_results, 0u);
  if (on_worker_thread) {
    EXPECT_EQ(worker->solved(), requests);
  }
  return q;
}

TEST(MpcWorker, TheMpcThreadGivesTheInlineClosedLoopBitForBit) {
  std::uint64_t inline_requests = 0, thread_requests = 0;
  const auto inline_run = run(false, inline_requests);
  const auto thread_run = run(true, thread_requests);
  ASSERT_EQ(inline_run.size(), thread_run.size());
  for (std::size_t k = 0; k < inline_run.size(); ++k) {
    ASSERT_EQ(inline_run[k], thread_run[k]) << "first difference after tick " << k;
  }
  EXPECT_EQ(inline_requests, thread_requests);
  EXPECT_GT(thread_requests, 30u);
}

}  // namespace
