// Tick timing statistics for the robot's loop: an observer for the loop runner (firmware/control/loop_runner.hpp,
// any record with read_ns/update_ns/write_ns/total_ns fields) plus the timer's wake-up latency and overruns.
// Fixed memory, O(1) per tick, no allocation. Read the numbers outside the tick (logging thread or at exit).
//
//   hal::rt::PeriodicTimer timer(2ms);  hal::rt::TickStatistics stats;
//   LoopRunner<N, Robot, Controller, hal::rt::MonotonicClock, hal::rt::TickStatisticsRef> runner(..., {&stats});
//   timer.start();
//   while (running) { const auto wake = timer.waitNext(); stats.recordWake(wake); runner.tick(wake.scheduled_ns); }
#pragma once

#include <cstdint>

#include "hal/rt/execution_histogram.hpp"
#include "hal/rt/periodic_timer.hpp"

namespace rmpwbc::hal::rt {

struct TickStatistics {
  ExecutionHistogram<> total;          // read + update + write
  ExecutionHistogram<> read;
  ExecutionHistogram<> update;
  ExecutionHistogram<> write;
  ExecutionHistogram<> wake_latency;   // woke - scheduled
  std::uint64_t overruns = 0;
  std::uint64_t missed_deadlines = 0;

  template <typename TickRecord>
  void onTick(const TickRecord& record) {
    total.record(record.total_ns);
    read.record(record.read_ns);
    update.record(record.update_ns);
    write.record(record.write_ns);
  }

  void recordWake(const PeriodicTimer::Wake& wake) {
    wake_latency.record(wake.woke_ns - wake.scheduled_ns);
    if (wake.overrun) ++overruns;
    missed_deadlines += wake.missed;
  }
};

// The loop runner keeps its observer by value; this forwards to statistics that live elsewhere (they are
// 200 KB: not something to copy or keep on the stack).
struct TickStatisticsRef {
  TickStatistics* statistics = nullptr;
  template <typename TickRecord>
  void onTick(const TickRecord& record) {
    if (statistics != nullptr) statistics->onTick(record);
  }
};

}  // namespace rmpwbc::hal::rt
