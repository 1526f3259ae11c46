#include "firmware/app/nonrealtime_service.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "firmware/app/gamepad_teleop.hpp"
#include "firmware/app/velocity_command_source.hpp"
#include "firmware/control/velocity_command.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "hal/rt/nonrealtime_thread.hpp"

namespace rmpwbc::app {
namespace {

// Records taken per pass of the loop before it looks at the operator's socket again: 64 ticks (128 ms at 500 Hz).
constexpr std::size_t kRecordsPerPass = 64;

const char* yesNo(bool b) { return b ? "yes" : "no"; }

double us(std::int64_t ns) { return 1e-3 * static_cast<double>(ns); }

// One word per pad state for the CSV (the status says it in a sentence).
const char* padStateWord(TeleopState s) {
  switch (s) {
    case TeleopState::kNotConfigured: return "none";
    case TeleopState::kAbsent: return "absent";
    case TeleopState::kReleased: return "released";
    case TeleopState::kRearm: return "rearm";
    case TeleopState::kCommanding: return "commanding";
    case TeleopState::kStale: return "stale";
    case TeleopState::kSilent: return "silent";
  }
  return "unknown";
}

}  // namespace

NonRealtimeService::NonRealtimeService(const RobotConfig& config, RecordRing& records, CommandRing& commands,
                                       CommandResultRing& results)
    : config_(config),
      records_(records),
      commands_(commands),
      results_(results),
      tick_total_(std::make_unique<hal::rt::ExecutionHistogram<>>()),
      tick_read_(std::make_unique<hal::rt::ExecutionHistogram<>>()),
      tick_control_(std::make_unique<hal::rt::ExecutionHistogram<>>()),
      tick_write_(std::make_unique<hal::rt::ExecutionHistogram<>>()),
      wake_(std::make_unique<hal::rt::ExecutionHistogram<>>()) {}

NonRealtimeService::~NonRealtimeService() { stop(); }

std::string NonRealtimeService::open() {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string& path = config_.operator_socket;
  std::memcpy(address.sun_path, path.c_str(), path.size());
  struct stat info {};
  if (::lstat(path.c_str(), &info) == 0) {
    if (!S_ISSOCK(info.st_mode)) return "operator socket " + path + ": exists and is not a socket";
    ::unlink(path.c_str());  // left by an earlier run
  }
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return "operator socket: socket(): " + std::string(std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const std::string e = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return "operator socket " + path + ": bind(): " + e + " (does the folder exist and is it writable?)";
  }
  const std::string& lp = config_.log_path;
  if (lp.size() > 5 && lp.compare(lp.size() - 5, 5, ".mcap") == 0) {
    mcap_ = std::make_unique<FirmwareRunLog>();
    log::McapWriterOptions options;
    options.chunk_bytes = static_cast<std::uint64_t>(config_.log_chunk_bytes);
    options.chunk_duration_ns = static_cast<std::uint64_t>(std::llround(config_.log_chunk_seconds * 1e9));
    options.compression = *log::mcap::parseCompressionOption(config_.log_compression);  // validated by the config
    if (const std::string e = mcap_->open(lp, options); !e.empty()) return "log " + e;
  } else if (config_.log_path != "none") {
    log_ = std::fopen(config_.log_path.c_str(), "w");
    if (log_ == nullptr) return "log " + config_.log_path + ": " + std::strerror(errno);
    writeLogHeader();
  }
  if (config_.live_enabled) {
    live_source_ = std::make_unique<FirmwareLiveSource>(config_.live_rate_hz);
    telemetry::TelemetryServerSettings live;
    live.address = config_.live_address;
    live.port = config_.live_port;
    live.max_clients = config_.live_max_clients;
    live.name = "pat-firmware";
    const int avoid_cpu = config_.control_cpu;
    live.on_thread_start = [avoid_cpu] {
      if (const std::string e = hal::rt::leaveRealtimeScheduling(avoid_cpu); !e.empty()) {
        std::fprintf(stderr, "pat-firmware: live view thread: %s\n", e.c_str());
      }
    };
    live.on_event = [](const std::string& line) {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    };
    live_ = std::make_unique<telemetry::TelemetryServer>(std::move(live), *live_source_);
    if (std::string e = live_->start(); !e.empty()) return e + " (live.address, live.port)";
    std::printf("pat-firmware: live view (Foxglove WebSocket, foxglove.websocket.v1) on ws://%s:%d, at most %d clients\n",
                config_.live_address.c_str(), live_->port(), config_.live_max_clients);
    std::fflush(stdout);
  }
  return {};
}

void NonRealtimeService::start() {
  running_.store(true);
  thread_ = std::thread([this] {
    // Started by the control thread after its real-time set-up: not at its priority, not on its CPU.
    if (const std::string e = hal::rt::leaveRealtimeScheduling(config_.control_cpu); !e.empty()) {
      std::fprintf(stderr, "pat-firmware: non-real-time thread: %s\n", e.c_str());
    }
    loop();
  });
}

void NonRealtimeService::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  drainRecords(std::numeric_limits<std::size_t>::max());  // the control thread has stopped: all of them
  if (log_ != nullptr) {
    std::fclose(log_);
    log_ = nullptr;
  }
  if (mcap_ != nullptr && mcap_->isOpen()) {
    // Closed but kept: the final status still reports what the log holds (or lost).
    if (const std::string e = mcap_->close(); !e.empty()) std::fprintf(stderr, "pat-firmware: log %s\n", e.c_str());
  }
  // After the last records: a client sees the run to its end, then "server shutting down" (code 1001).
  if (live_ != nullptr) live_->stop();
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(config_.operator_socket.c_str());
    fd_ = -1;
  }
}

ServiceCounters NonRealtimeService::counters() {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

void NonRealtimeService::loop() {
  char buffer[256];
  bool behind = false;  // the last batch was full: more records wait, so look at the socket without sleeping
  while (running_.load()) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, behind ? 0 : 5);
    if (ready > 0 && (p.revents & POLLIN) != 0) {
      sockaddr_un peer{};
      socklen_t peer_len = sizeof(peer);
      const ssize_t n = ::recvfrom(fd_, buffer, sizeof(buffer) - 1, 0, reinterpret_cast<sockaddr*>(&peer), &peer_len);
      if (n >= 0) {
        std::string request(buffer, static_cast<std::size_t>(n));
        while (!request.empty() && (request.back() == '\n' || request.back() == ' ')) request.pop_back();
        std::string reply;
        handleRequest(request, reply);
        ::sendto(fd_, reply.data(), reply.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer), peer_len);
      }
    }
    takeResults();
    behind = drainRecords(kRecordsPerPass) == kRecordsPerPass;
  }
}

void NonRealtimeService::takeResults() {
  CommandResult result;
  while (results_.pop(result)) {
    std::lock_guard<std::mutex> lock(mutex_);
    kept_results_[result.sequence % kKeptResults] = result;
    if (result.sequence > newest_result_) newest_result_ = result.sequence;
  }
}

void NonRealtimeService::answerResult(std::uint32_t sequence, std::string& reply) {
  takeResults();
  std::lock_guard<std::mutex> lock(mutex_);
  const CommandResult& kept = kept_results_[sequence % kKeptResults];
  if (sequence == 0 || sequence >= next_sequence_) reply = "error: no command " + std::to_string(sequence);
  else if (kept.sequence == sequence) reply = kept.text.data();
  else if (sequence > newest_result_) reply = "pending";
  else if (sequence + kKeptResults <= newest_result_) {
    reply = "error: result of command " + std::to_string(sequence) + " no longer kept (only the last " +
            std::to_string(kKeptResults) + ")";
  } else {
    reply = "error: result of command " + std::to_string(sequence) + " lost (" + std::to_string(results_.dropped()) +
            " results dropped: this thread did not take them in time)";
  }
}

void NonRealtimeService::handleRequest(const std::string& request, std::string& reply) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.operator_requests;
  }
  if (request == "status") {
    // The newest tick the control thread has handed over, not the last one the log has taken: behind the log, the
    // robot's state and a command's effect show at once (this thread is the ring's consumer, so it may peek).
    TickLogRecord newest;
    if (records_.peekNewest(newest)) {
      std::lock_guard<std::mutex> lock(mutex_);
      newest_ = newest;
      have_newest_ = true;
    }
    reply = statusText();
    return;
  }
  if (request.rfind("result ", 0) == 0) {
    answerResult(static_cast<std::uint32_t>(std::strtoul(request.c_str() + 7, nullptr, 10)), reply);
    return;
  }
  OperatorMessage message;
  std::string error;
  if (!parseOperatorCommand(request, message, error)) {
    reply = "error: " + error + " (commands: status, hold, step, stop, damp, off, zero <joint>, walk <vx> <vy> <wz> [--for <s>], result <n>)";
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  message.sequence = next_sequence_;
  if (!commands_.push(message)) {
    reply = "error: command queue full (the control thread is not taking commands)";
    return;
  }
  ++next_sequence_;
  reply = "queued " + std::to_string(message.sequence);
}

std::size_t NonRealtimeService::drainRecords(std::size_t max_records) {
  TickLogRecord r;
  std::size_t taken = 0;
  while (taken < max_records && records_.pop(r)) {
    ++taken;
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.records;
    tick_total_->record(r.total_ns);
    tick_read_->record(r.read_ns);
    tick_control_->record(r.control_ns);
    tick_write_->record(r.write_ns);
    if (config_.loop_mode == LoopMode::kRealtime) wake_->record(r.wake_latency_ns);
    if (r.overrun) ++overruns_;
    // Every lifecycle transition since the last record, in order, on the program's output.
    for (std::uint32_t n = printed_transitions_ + 1; n <= r.transitions; ++n) {
      const LifecycleTransition& t = r.history[(n - 1) % kLifecycleHistory];
      if (t.number != n) continue;  // more than the history holds happened within one tick: cannot happen
      std::printf("lifecycle: tick %lld: %s -> %s (%s)\n", static_cast<long long>(t.tick), toString(t.from),
                  toString(t.to), t.reason.data());
    }
    // The walking command's and the gamepad's events, likewise.
    for (std::uint32_t n = printed_teleop_events_ + 1; n <= r.teleop_events; ++n) {
      const TeleopEvent& e = r.teleop_history[(n - 1) % kTeleopEventHistory];
      if (e.number != n) {
        std::printf("teleop: (events %u.. lost: more than %zu in one tick)\n", n, kTeleopEventHistory);
        continue;
      }
      std::printf("teleop: tick %lld: %s\n", static_cast<long long>(e.tick), e.text.data());
    }
    if (r.transitions > printed_transitions_ || r.teleop_events > printed_teleop_events_) std::fflush(stdout);
    printed_transitions_ = r.transitions;
    printed_teleop_events_ = r.teleop_events;
    latest_ = r;
    have_latest_ = true;
    if (live_source_ != nullptr) live_source_->offer(r);
    if ((log_ != nullptr || mcap_ != nullptr) && r.tick % static_cast<std::uint64_t>(config_.log_every_ticks) == 0) {
      if (log_ != nullptr) writeLogLine(r);
      if (mcap_ != nullptr) {
        const bool was_failing = !mcap_->writer().error().empty();
        mcap_->record(r);
        // Once, when a write fails (full disk, I/O error): the log stops, the robot does not; `pat-ctl status`
        // shows the error and the messages lost since.
        if (!was_failing && !mcap_->writer().error().empty()) {
          std::fprintf(stderr, "pat-firmware: log stopped: %s; the control loop goes on\n", mcap_->writer().error().c_str());
        }
      }
      ++counters_.log_lines;
    }
  }
  return taken;
}

std::string NonRealtimeService::statusText() {
  std::string extra = extra_status_ ? extra_status_() : std::string();
  std::lock_guard<std::mutex> lock(mutex_);
  const TickLogRecord& r = have_newest_ && newest_.tick > latest_.tick ? newest_ : latest_;
  std::ostringstream s;
  s << "state: " << toString(r.state) << "\n";
  s << "reason: " << (have_latest_ || have_newest_ ? r.reason.data() : "start-up") << "\n";
  s << "fault_latched: " << yesNo(r.fault_latched) << "\n";
  s << "loop: " << (config_.loop_mode == LoopMode::kLockstep ? "lockstep" : "realtime") << "\n";
  s << "tick: " << r.tick << "\n";
  s << "time_s: " << 1e-9 * static_cast<double>(r.time_ns) << "\n";
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "tick_us: p50 " << us(tick_total_->p50Ns()) << " p99 " << us(tick_total_->p99Ns()) << " max "
    << us(tick_total_->maxNs()) << "\n";
  s << "tick_control_us: p50 " << us(tick_control_->p50Ns()) << " p99 " << us(tick_control_->p99Ns()) << " max "
    << us(tick_control_->maxNs()) << "\n";
  s << "wake_latency_us: p50 " << us(wake_->p50Ns()) << " p99 " << us(wake_->p99Ns()) << " max "
    << us(wake_->maxNs()) << "\n";
  s << "overruns: " << overruns_ << "\n";
  s << "control_thread_allocations: " << r.control_thread_allocations << "\n";
  s << "frames_sent: " << r.frames_sent << "\n";
  s << "frames_received: " << r.frames_received << "\n";
  s << "replies_received: " << r.replies_received << "\n";
  s << "stale_joint_reads: " << r.stale_joint_reads << "\n";
  s << "clamped_commands: " << r.clamped_commands << "\n";
  s << "transport_errors: " << r.transport_errors << "\n";
  s << "unknown_id_frames: " << r.unknown_id_frames << "\n";
  s << "malformed_frames: " << r.malformed_frames << "\n";
  s << "safe_off: " << hal::motor::toString(r.safe_off_phase) << " (attempts " << r.safe_off_attempts
    << ", motors confirmed off " << static_cast<int>(r.safe_off_confirmed) << "/" << kLogJoints << ")\n";
  for (int j = 0; j < kLogJoints; ++j) {
    s << "motor " << config_.joints[static_cast<std::size_t>(j)].motor_id << " ("
      << config_.joints[static_cast<std::size_t>(j)].joint_name << "): stale_now " << r.consecutive_stale[static_cast<std::size_t>(j)]
      << " timeouts " << r.stale_reads_per_motor[static_cast<std::size_t>(j)] << " clamped "
      << r.clamped_per_motor[static_cast<std::size_t>(j)] << " velocity_saturated "
      << r.velocity_saturated_per_motor[static_cast<std::size_t>(j)] << "\n";
  }
  s << "imu_packets: " << r.imu_packets << " (rejected " << r.imu_rejected << ")\n";
  s << "mocap_packets: " << r.mocap_accepted << " (rejected " << r.mocap_rejected << ", lost " << r.mocap_lost << ")\n";
  s << "fault_flags: 0x" << std::hex << r.fault_flags << std::dec << "\n";
  s << "controller_safety: " << safety::toString(static_cast<safety::SafetyState>(r.safety_state)) << " ("
    << safety::toString(static_cast<safety::FaultReason>(r.safety_reason)) << ")\n";
  s << "mpc_requests: " << r.mpc_sequence << " (late " << r.mpc_late_results << ")\n";
  {
    // The walking command: who, what was handed to the controller, what it follows this tick.
    char line[256];
    s << "command_source: " << toString(static_cast<CommandSource>(r.command_source)) << "\n";
    if (r.state != LifecycleState::kStep) {
      std::snprintf(line, sizeof line, "command: none (not stepping; %llu requests handed to the controller so far)",
                    static_cast<unsigned long long>(r.velocity_requests));
    } else if (std::isinf(r.command_valid_until)) {
      std::snprintf(line, sizeof line, "command: vx %.3f vy %.3f wz %.3f (until replaced; %llu requests)",
                    r.command_request[0], r.command_request[1], r.command_request[2],
                    static_cast<unsigned long long>(r.velocity_requests));
    } else {
      std::snprintf(line, sizeof line, "command: vx %.3f vy %.3f wz %.3f (valid until %.3f s; %llu requests)",
                    r.command_request[0], r.command_request[1], r.command_request[2], r.command_valid_until,
                    static_cast<unsigned long long>(r.velocity_requests));
    }
    s << line << "\n";
    std::string notes;
    const char* axes[3] = {"vx", "vy", "wz"};
    const std::uint8_t bits[3] = {control::kAxisVx, control::kAxisVy, control::kAxisYaw};
    for (int i = 0; i < 3; ++i) {
      if ((r.command_clamped_axes & bits[i]) != 0) notes += std::string(notes.empty() ? "" : ", ") + axes[i] + " clamped";
      if ((r.command_deadband_axes & bits[i]) != 0) notes += std::string(notes.empty() ? "" : ", ") + axes[i] + " in the deadband";
    }
    if (r.command_stale) notes += std::string(notes.empty() ? "" : ", ") + "stale: ramping to zero";
    else if (r.command_ramping) notes += std::string(notes.empty() ? "" : ", ") + "ramping";
    std::snprintf(line, sizeof line, "command_applied: vx %.3f vy %.3f wz %.3f%s%s%s", r.command_shaped[0],
                  r.command_shaped[1], r.command_shaped[2], notes.empty() ? "" : " (", notes.c_str(), notes.empty() ? "" : ")");
    s << line << "\n";
    const auto ms = [this](std::int64_t ticks) { return static_cast<double>(ticks) * 1e-3 * config_.period_us; };
    std::snprintf(line, sizeof line,
                  "gamepad_teleop: %s; request vx %.3f vy %.3f wz %.3f; last report %.0f ms ago, last event %.0f ms ago, faults %llu",
                  toString(static_cast<TeleopState>(r.pad_state)), r.pad_request[0], r.pad_request[1], r.pad_request[2],
                  1e-6 * static_cast<double>(r.pad_report_age_ns), ms(r.pad_event_age_ticks),
                  static_cast<unsigned long long>(r.pad_faults));
    s << line << "\n";
  }
  s << "log_records: " << counters_.records << " (dropped " << records_.dropped() << ")\n";
  if (mcap_ != nullptr) {
    const log::McapWriter& w = mcap_->writer();
    s << "log_file: " << (!w.error().empty() ? "stopped" : w.isOpen() ? "writing" : "closed") << " (messages " << w.messageCount()
      << ", chunks " << w.chunkCount() << ", bytes " << w.bytesWritten() << ", lost " << w.lostMessages() << ")\n";
    if (!w.error().empty()) s << "log_error: " << w.error() << "\n";
  }
  if (live_ != nullptr) s << telemetry::formatStatus(live_->status());
  s << extra;
  return s.str();
}

void NonRealtimeService::writeLogHeader() {
  std::fprintf(log_, "# pat-firmware log, one line per tick (interim format; see firmware/app/README.md)\n");
  std::fprintf(log_, "tick,time_s,state,fault_flags,wake_latency_us,tick_us,control_us");
  for (const char* prefix : {"q", "qd", "tau", "q_des", "qd_des", "kp", "kd", "tau_ff"}) {
    for (int j = 0; j < kLogJoints; ++j) std::fprintf(log_, ",%s%d", prefix, j);
  }
  std::fprintf(log_, ",imu_qw,imu_qx,imu_qy,imu_qz,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,mocap_x,mocap_y,mocap_z,"
                     "mocap_vx,mocap_vy,mocap_vz,est_x,est_y,est_z,est_vx,est_vy,est_vz,gait_phase,safety,"
                     "min_collision_distance,mpc_requests,mpc_late,safe_off,safe_off_attempts,safe_off_confirmed,"
                     "cmd_source,cmd_vx,cmd_vy,cmd_wz,cmd_valid_until,applied_vx,applied_vy,applied_wz,pad_state,"
                     "pad_deadman,pad_vx,pad_vy,pad_wz,pad_frames,pad_faults,pad_disconnects,teleop_events\n");
}

void NonRealtimeService::writeLogLine(const TickLogRecord& r) {
  std::fprintf(log_, "%llu,%.6f,%s,%u,%.1f,%.1f,%.1f", static_cast<unsigned long long>(r.tick),
               1e-9 * static_cast<double>(r.time_ns), toString(r.state), r.fault_flags, us(r.wake_latency_ns),
               us(r.total_ns), us(r.control_ns));
  for (const auto* a : {&r.q, &r.qd, &r.tau, &r.q_des, &r.qd_des, &r.kp, &r.kd, &r.tau_ff}) {
    for (double v : *a) std::fprintf(log_, ",%.6g", v);
  }
  for (double v : r.imu_quaternion) std::fprintf(log_, ",%.6g", v);
  for (const auto* a : {&r.imu_gyro, &r.imu_accel, &r.mocap_position, &r.mocap_velocity, &r.estimated_base_position,
                        &r.estimated_base_velocity}) {
    for (double v : *a) std::fprintf(log_, ",%.6g", v);
  }
  std::fprintf(log_, ",%u,%u,%.6g,%llu,%llu,%s,%u,%u", r.gait_phase, r.safety_state, r.min_collision_distance,
               static_cast<unsigned long long>(r.mpc_sequence), static_cast<unsigned long long>(r.mpc_late_results),
               hal::motor::toString(r.safe_off_phase), r.safe_off_attempts, static_cast<unsigned>(r.safe_off_confirmed));
  // The walking command and the pad: %.17g for the numbers a later check compares with an in-process run.
  std::fprintf(log_, ",%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%d,%.17g,%.17g,%.17g,%llu,%llu,%llu,%u\n",
               toString(static_cast<CommandSource>(r.command_source)), r.command_request[0], r.command_request[1],
               r.command_request[2], r.command_valid_until, r.command_shaped[0], r.command_shaped[1], r.command_shaped[2],
               padStateWord(static_cast<TeleopState>(r.pad_state)), r.pad_deadman ? 1 : 0, r.pad_request[0], r.pad_request[1],
               r.pad_request[2], static_cast<unsigned long long>(r.pad_frames), static_cast<unsigned long long>(r.pad_faults),
               static_cast<unsigned long long>(r.pad_disconnects), r.teleop_events);
}

}  // namespace rmpwbc::app
