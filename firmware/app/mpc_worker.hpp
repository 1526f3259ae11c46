// The MPC on a thread of its own, below the control thread's priority (pat-firmware): the control tick posts a
// request (a copy, through a lock-free ring) on the ticks the controller asks for one, the worker solves it with
// its own ConvexMpc configured like the controller's, and the tick takes the result back before it is due
// (LocomotionConfig::mpc_latency_ticks later). Neither side blocks the other and the control thread makes no
// system call: the worker polls its ring every `poll_period`. Because the worker's MPC sees the same requests in
// the same order as the controller's own would, its results are the inline solve's, bit for bit.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "firmware/control/mpc_handoff.hpp"
#include "firmware/mpc/convex_mpc.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "hal/rt/spsc_ring.hpp"

namespace rmpwbc::app {

template <int kHorizon>
class MpcWorker {
 public:
  using Request = control::MpcRequest<kHorizon>;

  MpcWorker() : mpc_(std::make_unique<mpc::ConvexMpc<kHorizon>>()), output_(std::make_unique<mpc::MpcOutput<kHorizon>>()) {}
  ~MpcWorker() { stop(); }
  MpcWorker(const MpcWorker&) = delete;
  MpcWorker& operator=(const MpcWorker&) = delete;

  // Start-up: the controller's MPC settings (validated by the controller already).
  void configure(const mpc::MpcParameters& parameters, const mpc::SrbParameters& srb) {
    mpc_->setParameters(parameters, srb);
  }

  // Starts the thread with its real-time settings (priority below the control thread's, its own CPU). Returns
  // the real-time report's summary for the start-up log.
  std::string start(const hal::rt::RealtimeSettings& settings, std::chrono::microseconds poll_period) {
    poll_period_ = poll_period;
    running_.store(true);
    std::string summary;
    std::atomic<bool> configured{false};
    thread_ = std::thread([this, settings, &summary, &configured] {
      hal::rt::RealtimeSettings s = settings;
      s.lock_memory = false;  // the process did it already
      summary = hal::rt::configureRealtime(s).summary();
      configured.store(true);
      loop();
    });
    while (!configured.load()) std::this_thread::sleep_for(std::chrono::microseconds(100));
    return summary;
  }

  void stop() {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
  }

  // Control thread: hand over a request (false if the worker is two requests behind: counted by the caller).
  bool post(const Request& request) { return requests_.push(request); }
  // Control thread: a finished result, if any.
  bool take(control::MpcResult& result) { return results_.pop(result); }

  [[nodiscard]] std::uint64_t solved() const { return solved_.load(std::memory_order_relaxed); }
  // Longest solve so far (ns): the number the latency budget is checked against.
  [[nodiscard]] std::int64_t maxSolveNs() const { return max_solve_ns_.load(std::memory_order_relaxed); }

 private:
  void loop() {
    Request request;
    control::MpcResult result;
    while (running_.load(std::memory_order_relaxed)) {
      if (!requests_.pop(request)) {
        std::this_thread::sleep_for(poll_period_);
        continue;
      }
      // A new controller start numbers its requests from 1 again: forget the previous run's warm start, as the
      // controller's own MPC does in start().
      if (request.sequence == 1) mpc_->reset();
      const auto t0 = std::chrono::steady_clock::now();
      control::solveMpcRequest(*mpc_, request, *output_, result);
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
      if (ns > max_solve_ns_.load(std::memory_order_relaxed)) max_solve_ns_.store(ns, std::memory_order_relaxed);
      solved_.fetch_add(1, std::memory_order_relaxed);
      while (!results_.push(result) && running_.load(std::memory_order_relaxed)) {
        std::this_thread::sleep_for(poll_period_);
      }
    }
  }

  std::unique_ptr<mpc::ConvexMpc<kHorizon>> mpc_;
  std::unique_ptr<mpc::MpcOutput<kHorizon>> output_;
  hal::rt::SpscRing<Request, 2> requests_;
  hal::rt::SpscRing<control::MpcResult, 2> results_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::chrono::microseconds poll_period_{100};
  std::atomic<std::uint64_t> solved_{0};
  std::atomic<std::int64_t> max_solve_ns_{0};
};

}  // namespace rmpwbc::app
