// Everything of pat-firmware that must not run on the control thread, on one ordinary thread: it drains the
// control thread's per-tick records (lock-free ring; a full ring drops records and counts them, it never blocks
// the tick), keeps the timing histograms, writes the log, and serves the operator's socket (operator_channel.hpp).
// Commands go the other way through a second ring and are taken by the control thread at its next tick; their
// outcomes come back through a third, apart from the records, so that neither `result <n>` nor `status` waits for
// the log (status shows the newest record in the ring, not the last one the log has taken).
// With live.enabled it also runs the live view (firmware/telemetry/, its own thread): every drained record is
// offered to it through one more lock-free ring (firmware_live_source.hpp), so neither the tick nor the log waits
// for a client.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "firmware/app/firmware_live_source.hpp"
#include "firmware/app/firmware_run_log.hpp"
#include "firmware/app/operator_channel.hpp"
#include "firmware/app/robot_config.hpp"
#include "firmware/app/tick_log_record.hpp"
#include "firmware/telemetry/telemetry_server.hpp"
#include "hal/rt/execution_histogram.hpp"
#include "hal/rt/spsc_ring.hpp"

namespace rmpwbc::app {

using RecordRing = hal::rt::SpscRing<TickLogRecord, 1024>;
using CommandRing = hal::rt::SpscRing<OperatorMessage, 16>;
// As many as commands can be queued: the control thread takes at most one a tick and the service takes the results
// on every pass, so a full ring means a service stalled for 16 commands (the result is then dropped and counted).
using CommandResultRing = hal::rt::SpscRing<CommandResult, 16>;

struct ServiceCounters {
  std::uint64_t records = 0;
  std::uint64_t log_lines = 0;
  std::uint64_t operator_requests = 0;
};

class NonRealtimeService {
 public:
  NonRealtimeService(const RobotConfig& config, RecordRing& records, CommandRing& commands, CommandResultRing& results);
  ~NonRealtimeService();
  NonRealtimeService(const NonRealtimeService&) = delete;
  NonRealtimeService& operator=(const NonRealtimeService&) = delete;

  // Start-up: binds the operator socket, opens the log and starts the live view (live.enabled). Returns an error
  // sentence, or empty.
  std::string open();
  void start();
  // Drains what is left, closes the log and the socket.
  void stop();

  // Extra lines for the status reply that only the program knows (MPC thread, real-time set-up).
  void setExtraStatus(std::function<std::string()> extra) { extra_status_ = std::move(extra); }
  // The status text (also what `pat-ctl status` prints).
  std::string statusText();
  [[nodiscard]] ServiceCounters counters();

 private:
  void loop();
  // Takes at most max_records from the ring (all of them when stopping); returns how many it took. The loop takes
  // them in batches so that the operator's socket is answered even while the log cannot keep up with the ticks
  // (the ring then fills and the control thread counts what it drops; the operator can still stop the robot).
  std::size_t drainRecords(std::size_t max_records);
  // Takes the command results the control thread has handed back into the kept ones (kKeptResults).
  void takeResults();
  void answerResult(std::uint32_t sequence, std::string& reply);
  void handleRequest(const std::string& request, std::string& reply);
  void writeLogHeader();
  void writeLogLine(const TickLogRecord& r);

  const RobotConfig& config_;
  RecordRing& records_;
  CommandRing& commands_;
  CommandResultRing& results_;
  int fd_ = -1;
  std::FILE* log_ = nullptr;          // log.path: the interim CSV
  std::unique_ptr<FirmwareRunLog> mcap_;  // log.path ending in .mcap: MCAP instead (firmware_run_log.hpp)
  std::unique_ptr<FirmwareLiveSource> live_source_;    // live.enabled: the live view's records
  std::unique_ptr<telemetry::TelemetryServer> live_;   // and its server
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::function<std::string()> extra_status_;

  std::mutex mutex_;  // between this thread and statusText() callers (the main thread at exit)
  TickLogRecord latest_{};      // the last record the log has taken
  bool have_latest_ = false;
  TickLogRecord newest_{};      // the newest in the ring when status was last asked (this thread's peek)
  bool have_newest_ = false;
  std::uint32_t next_sequence_ = 1;
  std::uint32_t printed_transitions_ = 0;
  std::uint32_t printed_teleop_events_ = 0;
  // The last results by sequence number (slot sequence % kKeptResults), and the highest sequence with a result.
  static constexpr std::size_t kKeptResults = 64;
  std::array<CommandResult, kKeptResults> kept_results_{};
  std::uint32_t newest_result_ = 0;
  std::unique_ptr<hal::rt::ExecutionHistogram<>> tick_total_, tick_read_, tick_control_, tick_write_, wake_;
  std::uint64_t overruns_ = 0;
  ServiceCounters counters_{};
};

}  // namespace rmpwbc::app
