// The MPC hand-off (firmware/control/mpc_handoff.hpp): with its solves done outside the controller (as pat-firmware's
// MPC thread does), the closed loop is the inline one bit for bit; a result that is late is counted and applied
// when it comes, never silently replaced. On the shipped configuration (sim_host/config/pat.cfg).
#include <gtest/gtest.h>

#include <memory>

#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/control/mpc_handoff.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"

namespace {

using namespace rmpwbc;
using sim::PatController;

constexpr int kTicks = 900;  // 1.8 s: standing, the step command at 0.1 s, the first steps

control::LocomotionConfig shippedConfig() {
  return control::loadLocomotionConfig(RMPWBC_SOURCE_DIR "/sim_host/config/pat.cfg");
}

struct Trace {
  std::vector<sim::Pat::ConfigVector> q;
  std::uint64_t late = 0;
  std::uint64_t requests = 0;
};

// `hold_back`: ticks an external result is withheld past the tick it was requested on (0: handed back at once).
Trace run(bool external, int hold_back) {
  auto controller = std::make_unique<PatController>();
  const control::LocomotionConfig config = shippedConfig();
  EXPECT_EQ(controller->setConfig(config), nullptr);
  auto mpc = std::make_unique<mpc::ConvexMpc<mpc::kDefaultHorizon>>();
  auto output = std::make_unique<mpc::MpcOutput<mpc::kDefaultHorizon>>();
  mpc->setParameters(config.mpc, config.srb);
  if (external) controller->setMpcExecution(control::MpcExecution::kExternal);
  auto s = sim::makePatSimulation(sim::standingConfiguration({}), 1);
  Trace trace;
  bool commanded = false;
  control::MpcResult pending;
  int pending_for = -1;
  s->run(*controller, kTicks, [&](const sim::PatSimulation& sim, const control::TickRecord&) {
    if (external) {
      if (const auto* request = controller->newMpcRequest()) {
        if (request->sequence == 1) mpc->reset();
        control::solveMpcRequest(*mpc, *request, *output, pending);
        pending_for = hold_back;
      }
      if (pending_for >= 0 && pending_for-- == 0) {
        EXPECT_TRUE(controller->offerMpcResult(pending));
      }
    }
    if (!commanded && sim.time() >= 0.1) {
      controller->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    trace.q.push_back(sim.q());
    return true;
  });
  trace.late = controller->status().mpc_late_results;
  trace.requests = controller->status().mpc_sequence;
  return trace;
}

TEST(MpcHandoff, ShippedConfigurationDelaysTheMpc) {
  // The robot solves on its own thread: the shipped configuration must give it at least one tick.
  EXPECT_GE(shippedConfig().mpc_latency_ticks, 1);
}

TEST(MpcHandoff, ExternalSolvesGiveTheInlineClosedLoopBitForBit) {
  const Trace inline_run = run(false, 0);
  const Trace external_run = run(true, 0);
  ASSERT_EQ(inline_run.q.size(), external_run.q.size());
  for (std::size_t k = 0; k < inline_run.q.size(); ++k) {
    ASSERT_EQ(inline_run.q[k], external_run.q[k]) << "first difference after tick " << k;
  }
  EXPECT_EQ(external_run.late, 0u);
  EXPECT_EQ(inline_run.requests, external_run.requests);
  EXPECT_GT(inline_run.requests, 50u);
}

TEST(MpcHandoff, LateResultsAreCountedAndChangeTheRun) {
  const int latency = shippedConfig().mpc_latency_ticks;
  // Withheld one tick past the tick it is due on: every result is late.
  const Trace late_run = run(true, latency + 1);
  EXPECT_EQ(late_run.late, late_run.requests);
  const Trace inline_run = run(false, 0);
  EXPECT_NE(late_run.q.back(), inline_run.q.back()) << "a late MPC must not be indistinguishable from a timely one";
}

TEST(MpcHandoff, ResultsThatAnswerNoRequestAreRefused) {
  auto controller = std::make_unique<PatController>();
  ASSERT_EQ(controller->setConfig(shippedConfig()), nullptr);
  controller->setMpcExecution(control::MpcExecution::kExternal);
  control::MpcResult stray;
  stray.sequence = 7;
  EXPECT_FALSE(controller->offerMpcResult(stray));  // nothing outstanding before the first tick
}

}  // namespace
