#include "sim_host/hil/pat_hil_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/can/error.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>

#include "firmware/app/operator_channel.hpp"
#include "hal/imu/mip_imu_parser.hpp"
#include "hal/mocap/mocap_packet.hpp"
#include "hal/unixcan/unix_can_transport.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "sim_host/hil/external_motor_actuation.hpp"
#include "sim_host/hil/hil_gamepad_fifo.hpp"
#include "sim_host/hil/imu_packet_faults.hpp"
#include "sim_host/simulation/run_recorder.hpp"

namespace rmpwbc::sim {
namespace {

using Clock = std::chrono::steady_clock;

// The pseudo-terminal the IMU's bytes go through: the master is ours, the slave is linked at a fixed path for the
// robot configuration. We keep the slave open too (raw mode from the start, so nothing is echoed or cooked even
// before the program configures it, and the line never hangs up between program runs).
class ImuPseudoTerminal {
 public:
  explicit ImuPseudoTerminal(const std::string& link) : link_(link) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
      throw std::runtime_error("cannot create a pseudo-terminal for the IMU");
    }
    const char* name = ::ptsname(master_);
    if (name == nullptr) throw std::runtime_error("ptsname() failed");
    slave_name_ = name;
    slave_ = ::open(name, O_RDWR | O_NOCTTY);
    termios tio{};
    if (slave_ < 0 || ::tcgetattr(slave_, &tio) != 0) throw std::runtime_error("cannot open the IMU pty slave");
    ::cfmakeraw(&tio);
    ::tcsetattr(slave_, TCSANOW, &tio);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL, 0) | O_NONBLOCK);
    std::filesystem::remove(link_);
    std::filesystem::create_symlink(slave_name_, link_);
  }
  ~ImuPseudoTerminal() {
    std::error_code ignored;
    std::filesystem::remove(link_, ignored);
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  bool write(const std::uint8_t* bytes, std::size_t n) {
    return ::write(master_, bytes, n) == static_cast<ssize_t>(n);
  }

 private:
  std::string link_;
  std::string slave_name_;
  int master_ = -1;
  int slave_ = -1;
};

class MocapSender {
 public:
  explicit MocapSender(int port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("cannot create the mocap UDP socket");
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<std::uint16_t>(port));
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~MocapSender() { ::close(fd_); }
  void send(const io::MocapSample& sample, std::int64_t time_ns) {
    hal::mocap::MocapPacket p;
    p.sequence = ++sequence_;
    p.sender_time_ns = time_ns;
    for (int i = 0; i < 3; ++i) {
      p.position[static_cast<std::size_t>(i)] = sample.position[i];
      p.velocity[static_cast<std::size_t>(i)] = sample.velocity[i];
    }
    std::uint8_t bytes[hal::mocap::kMocapPacketSize];
    hal::mocap::encodeMocapPacket(p, bytes);
    ::sendto(fd_, bytes, sizeof bytes, 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
  }

 private:
  int fd_ = -1;
  sockaddr_in to_{};
  std::uint32_t sequence_ = 0;
};

// The operator's command, as pat-ctl would send it: retried until the program's socket answers "queued".
bool operatorCommand(const std::string& socket, const std::string& command, double timeout_s, std::string& reply) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    if (app::operatorRequest(socket, command, 500, reply) && reply.rfind("queued", 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The program's status, polled until `done(status)` or `timeout_s`; false on timeout (`status` keeps the last).
template <typename Done>
bool waitForStatus(const std::string& socket, double timeout_s, std::string& status, Done done) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    if (app::operatorRequest(socket, "status", 500, status) && done(status)) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

// The value of a "key: <number> ..." line of the status (-1 if absent).
long long statusNumber(const std::string& status, const std::string& key) {
  const std::string k = "\n" + key + ": ";
  const auto at = status.find(k);
  if (at == std::string::npos) return -1;
  return std::strtoll(status.c_str() + at + k.size(), nullptr, 10);
}

// The program's pad reader has taken every byte written to the pad (so its control thread sees them on its next
// tick): the lockstep hand-off of the pad.
bool waitForPadBytes(const std::string& socket, std::uint64_t written, std::string& status) {
  return waitForStatus(socket, 5.0, status, [written](const std::string& s) {
    return statusNumber(s, "gamepad_bytes") >= static_cast<long long>(written);
  });
}

// The encoder-slip fault's offset (rad at the joint): the in-process row's, far outside any joint's range.
constexpr double kEncoderSlipRad = 3.0;
// The error code the error-code fault reports (the in-process row's; e.g. over-temperature on T-motor firmware).
constexpr std::uint8_t kInjectedErrorCode = 3;
// The accelerometer bias (m/s^2, body x) of the imu-accel-bias fault: the in-process estimator-divergence row's,
// inside the sensor's range (20 g) and the parser's and monitor's plausibility limits.
constexpr double kAccelBias = 150.0;

// Legs hanging below the held body; HOLD ramps them to the stepping posture.
Pat::ConfigVector heldConfiguration() {
  Pat::ConfigVector q;
  q << 0, 0, 0.75, 0, 0, 0, 1, 0.0, -0.2, 0.5, 0.0, -0.2, 0.5;
  return q;
}

std::vector<std::string> hilColumns() {
  std::vector<std::string> c = {"t"};
  for (const char* n : {"px", "py", "pz", "qx", "qy", "qz", "qw"}) c.push_back(std::string("q_") + n);
  for (const char* j : {"l_abad", "l_hip", "l_knee", "r_abad", "r_hip", "r_knee"}) c.push_back(std::string("q_") + j);
  c.push_back("in_collision");
  return c;
}

}  // namespace

HilResult runHilServer(const HilOptions& o) {
  HilResult result;
  for (const std::string& path : {o.can_socket, o.imu_link, o.operator_socket}) {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  if (!o.out.empty()) std::filesystem::create_directories(o.out);

  hal::unixcan::UnixCanTransport can;
  if (const auto r = can.listen(o.can_socket); !r.ok) throw std::runtime_error(r.message);
  ImuPseudoTerminal imu(o.imu_link);
  MocapSender mocap(o.mocap_port);

  auto actuation_owner = std::make_unique<ExternalMotorActuation<6>>(can, hal::motor::patJointMapping());
  ExternalMotorActuation<6>& actuation = *actuation_owner;
  SimulationSettings settings;
  settings.seed = o.seed;
  auto sim = std::make_unique<PatSimulation>(Pat::kDescription, settings, std::move(actuation_owner));
  sim->reset(heldConfiguration(), Pat::TangentVector::Zero());
  sim->holdBase(true);
  for (int id : o.absent_motors) actuation.setAbsent(id);

  std::string reply;
  // The pad is plugged in before the operator starts: the program finds it (every 0.5 s it looks) while it is OFF,
  // where nothing waits for the simulator.
  std::unique_ptr<HilGamepadFifo> pad;
  std::mt19937_64 garbage_rng(o.seed ^ 0x9ad0u);
  if (!o.gamepad_fifo.empty()) {
    pad = std::make_unique<HilGamepadFifo>(o.gamepad_fifo);
    std::string status;
    if (!waitForStatus(o.operator_socket, o.connect_timeout, status,
                       [](const std::string& st) { return st.find("\ngamepad: connected") != std::string::npos; })) {
      result.error = "pat-firmware did not find the pad at " + o.gamepad_fifo + " (is gamepad.device set to it?)";
      return result;
    }
  }
  std::size_t next_action = 0;
  struct PendingResult {
    std::size_t action;
    std::string sequence;
  };
  std::vector<PendingResult> pending_results;  // the script's pat-ctl commands whose outcome is not known yet
  if (!operatorCommand(o.operator_socket, "hold", o.connect_timeout, reply)) {
    result.error = "pat-firmware did not take `hold` on " + o.operator_socket + " (" + reply + ")";
    return result;
  }
  if (const auto r = can.accept(std::chrono::milliseconds(static_cast<int>(o.connect_timeout * 1000))); !r.ok) {
    result.error = r.message;
    return result;
  }

  const double dt = sim->settings().control_period;
  const auto hold_ticks = static_cast<std::int64_t>(std::llround(o.hold_time / dt));
  const auto run_ticks = static_cast<std::int64_t>(std::llround(o.duration / dt));
  RunRecorder table(hilColumns(), static_cast<std::size_t>(run_ticks));
  std::vector<double> row(table.columnCount());
  std::vector<bool> fault_done(o.faults.size(), false);
  bool released = false;
  bool imu_on = true;
  bool mocap_on = true;
  bool mocap_nan = false;
  bool imu_accel_bias = false;
  bool bus_off_now = false;   // the error frame goes ahead of this period's replies
  bool close_can = false;     // the CAN end is closed instead of answering this period
  std::int64_t bus_off_until_tick = -1;  // bus-off-for: the bus works again from this tick on (result.ticks)
  bool watching_hold = false; // --no-step: the bus is read back from the end of the hold time
  int bad_frames_id = 0;
  HilFaultKind imu_fault = HilFaultKind::kStopImu;  // kStopImu here: none of the IMU packet faults
  std::array<std::uint8_t, hal::imu::kMipMaxPacketSize> frozen_bytes{};
  std::size_t frozen_size = 0;
  bool stop_sent = false;
  std::string step_sequence;  // the `step` command's number, until its outcome is known
  std::int64_t since_release = 0;
  const auto idle = std::chrono::microseconds(static_cast<std::int64_t>(o.connect_timeout * 1e6));
  auto next_wake = Clock::now();

  for (;;) {
    CollectResult c;
    if (o.lockstep) {
      if (o.pace > 0.0) {
        // Paced lockstep (--pace): one period per 2 ms / pace of wall time at most; after a stall (the machine
        // was busy) the pace restarts from now instead of running fast to catch up.
        next_wake += std::chrono::nanoseconds(static_cast<std::int64_t>(2e6 / o.pace));
        const auto now = Clock::now();
        if (next_wake < now - std::chrono::milliseconds(100)) next_wake = now;
        std::this_thread::sleep_until(next_wake);
      }
      c = actuation.collect(idle, true);
    } else {
      next_wake += std::chrono::microseconds(2000);
      std::this_thread::sleep_until(next_wake);
      c = actuation.collect(std::chrono::microseconds(0), false);
    }
    if (c == CollectResult::kClosed) break;
    if (o.lockstep && c == CollectResult::kIdle) {
      result.error = "pat-firmware stopped sending (no SYNC within " + std::to_string(o.connect_timeout) + " s)";
      break;
    }
    ++result.ticks;
    if (bus_off_until_tick >= 0 && static_cast<std::int64_t>(result.ticks) >= bus_off_until_tick) {
      // The controller restarts: the frames that follow reach the motors, and what the program sends from here
      // (the retried off sequence) is read back from the bus.
      actuation.setBusOff(false);
      actuation.watch();
      result.bus_back_time = sim->time();
      bus_off_until_tick = -1;
    }
    if (!pending_results.empty()) {
      // The script's oldest pat-ctl command: taken on the tick that just ended unless another was queued before it
      // (one command per tick). Its result may still be on its way back from the control thread: a moment's retry.
      std::string outcome = "pending";
      for (int attempt = 0; attempt < 100 && outcome == "pending"; ++attempt) {
        if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        app::operatorRequest(o.operator_socket, "result " + pending_results.front().sequence, 2000, outcome);
      }
      if (outcome != "pending") {
        const HilAction& a = o.script[pending_results.front().action];
        char head[96];
        std::snprintf(head, sizeof head, "script: t %.3f s (line %d): ", a.time, a.line);
        result.script_log.push_back(std::string(head) + a.text + " -> " + outcome);
        pending_results.erase(pending_results.begin());
      }
    }
    if (!step_sequence.empty()) {
      // The program took `step` on the tick that just ended: it must have accepted it.
      std::string outcome;
      app::operatorRequest(o.operator_socket, "result " + step_sequence, 2000, outcome);
      if (outcome != "accepted") {
        result.error = "pat-firmware did not accept `step`: " + outcome;
        break;
      }
      step_sequence.clear();
      result.stepped = true;
      // From now on a stop of the program's own (a fault, a signal) is read back from the bus.
      actuation.watch();
    }
    if (!o.step && static_cast<std::int64_t>(result.ticks) > hold_ticks) {
      // --no-step: the operator leaves the robot held; whatever the program does from here is read back.
      if (!watching_hold) actuation.watch();
      watching_hold = true;
      sim->advance();
      ++since_release;
    } else if (!released && static_cast<std::int64_t>(result.ticks) > hold_ticks) {
      // The operator sets the robot down and commands `step`: from here the run is an in-process run's.
      if (!operatorCommand(o.operator_socket, "step", 2.0, reply)) {
        result.error = "pat-firmware did not take `step` (" + reply + ")";
        break;
      }
      step_sequence = reply.substr(7);  // "queued <n>"
      sim->reset(standingConfiguration({}), Pat::TangentVector::Zero());
      if (o.push_force != 0.0 && o.push_duration > 0.0) {
        const double a = o.push_direction_deg * std::numbers::pi / 180.0;
        sim->addBasePush(BasePush{o.push_force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), o.push_start,
                                  o.push_duration});
      }
      released = true;
    } else {
      sim->advance();
      if (released) ++since_release;
    }
    if (released) {
      const double t = sim->time();  // after the release: controller time
      for (std::size_t i = 0; i < o.faults.size(); ++i) {
        if (fault_done[i] || t < o.faults[i].time) continue;
        fault_done[i] = true;
        switch (o.faults[i].kind) {
          case HilFaultKind::kSilenceMotor:
            for (int j = 0; j < 6; ++j) {
              if (actuation.motors().motor(j).mapping().motor_id == o.faults[i].motor_id) {
                actuation.motors().motor(j).setResponding(false);
              }
            }
            break;
          case HilFaultKind::kSilenceAllMotors:
            for (int j = 0; j < 6; ++j) actuation.motors().motor(j).setResponding(false);
            break;
          case HilFaultKind::kBadFrames: bad_frames_id = o.faults[i].motor_id; break;
          case HilFaultKind::kLateReplies: actuation.setLateReplies(o.faults[i].motor_id); break;
          case HilFaultKind::kStopImu: imu_on = false; break;
          case HilFaultKind::kImuBadChecksum: imu_fault = o.faults[i].kind; break;
          case HilFaultKind::kImuFrozen: imu_fault = o.faults[i].kind; break;
          case HilFaultKind::kStopMocap: mocap_on = false; break;
          case HilFaultKind::kMocapNan: mocap_nan = true; break;
          case HilFaultKind::kImuNan: imu_fault = o.faults[i].kind; break;
          case HilFaultKind::kImuAccelBias: imu_accel_bias = true; break;
          case HilFaultKind::kEncoderSlip:
            actuation.setReplyFault(o.faults[i].motor_id, ReplyFault::kEncoderSlip, kEncoderSlipRad);
            break;
          case HilFaultKind::kFullScale: actuation.setReplyFault(o.faults[i].motor_id, ReplyFault::kFullScale); break;
          case HilFaultKind::kTorqueAtLimit:
            actuation.setReplyFault(o.faults[i].motor_id, ReplyFault::kTorqueAtLimit);
            break;
          case HilFaultKind::kErrorCode:
            actuation.setReplyFault(o.faults[i].motor_id, ReplyFault::kErrorCode, 0.0, kInjectedErrorCode);
            break;
          case HilFaultKind::kVelocityFullScale:
            actuation.setReplyFault(o.faults[i].motor_id, ReplyFault::kVelocityFullScale);
            break;
          case HilFaultKind::kBusOff: bus_off_now = true; break;
          case HilFaultKind::kBusOffFor:
            // The error frame first (this period), then frames lost from the next collect on.
            bus_off_now = true;
            actuation.setBusOff(true);
            bus_off_until_tick = static_cast<std::int64_t>(result.ticks) +
                                 static_cast<std::int64_t>(std::llround(o.faults[i].duration_ms * 1e-3 / dt));
            break;
          case HilFaultKind::kCanClosed: close_can = true; break;
        }
      }
      // The operator's script: its pat-ctl commands queued, its pad's reports written and taken by the program's
      // reader, before this period's answer (so the program's next tick sees them, in every run).
      while (next_action < o.script.size() && o.script[next_action].time <= t + 1e-9 && !stop_sent) {
        const HilAction& a = o.script[next_action];
        char head[96];
        std::snprintf(head, sizeof head, "script: t %.3f s (line %d): ", a.time, a.line);
        std::string status;
        if (a.kind == HilActionKind::kOperator) {
          if (!operatorCommand(o.operator_socket, a.command, 2.0, reply)) {
            result.script_log.push_back(std::string(head) + a.text + " -> not taken: " + reply);
          } else {
            pending_results.push_back({next_action, reply.substr(7)});
          }
        } else if (!pad || !pad->plugged()) {
          result.script_log.push_back(std::string(head) + a.text + " -> no pad (--gamepad, or unplugged)");
        } else if (a.kind == HilActionKind::kPadUnplug) {
          pad->unplug();
          const bool gone = waitForStatus(o.operator_socket, 5.0, status, [](const std::string& st) {
            return st.find("\ngamepad: absent") != std::string::npos;
          });
          result.script_log.push_back(std::string(head) + a.text + (gone ? " -> the program's reader saw it go"
                                                                           : " -> the program did not notice"));
        } else {
          if (a.kind == HilActionKind::kPadReport) pad->report(a.events, t);
          else pad->garbage(a.garbage_bytes, garbage_rng);
          const bool taken = waitForPadBytes(o.operator_socket, pad->bytesWritten(), status);
          result.script_log.push_back(std::string(head) + a.text + " -> " +
                                      (taken ? "taken by the program's reader (" + std::to_string(pad->bytesWritten()) + " bytes in all)"
                                             : "NOT taken by the program's reader within 5 s"));
          if (!taken) {
            result.error = "pat-firmware's gamepad reader did not take the pad's bytes (" + a.text + ")";
          }
        }
        ++next_action;
      }
      if (!result.error.empty()) break;
      if (since_release <= run_ticks) {
        std::size_t k = 0;
        row[k++] = t;
        for (int i = 0; i < 13; ++i) row[k++] = sim->q()[i];
        row[k++] = sim->selfCollisions().inCollision() ? 1.0 : 0.0;
        table.addRow(row.data());
      }
    }
    // Sensors first, replies last: when the program has its replies, this period's samples are on their way.
    const std::int64_t t_ns = static_cast<std::int64_t>(result.ticks) * 2'000'000;
    if (imu_on) {
      if (imu_fault == HilFaultKind::kImuFrozen && frozen_size > 0) {
        imu.write(frozen_bytes.data(), frozen_size);  // the very bytes of the sample at the fault time
      } else {
        io::ImuSample sample = sim->imuSample();
        if (imu_accel_bias) sample.linear_acceleration.x() += kAccelBias;
        std::array<std::uint8_t, hal::imu::kMipMaxPacketSize> bytes{};
        const std::size_t n = hal::imu::encodeImuSample(sample, hal::imu::MipImuSettings{}, bytes.data(), bytes.size());
        if (n > 0 && imu_fault == HilFaultKind::kImuBadChecksum) breakImuChecksum(bytes.data(), n);
        if (n > 0 && imu_fault == HilFaultKind::kImuNan) putNanInImuGyroX(bytes.data(), n);
        if (n > 0 && imu_fault == HilFaultKind::kImuFrozen) {
          frozen_bytes = bytes;
          frozen_size = n;
        }
        if (n > 0) imu.write(bytes.data(), n);
      }
    }
    if (mocap_on) {
      io::MocapSample sample = sim->mocapSample();
      if (mocap_nan) sample.position.z() = std::numeric_limits<double>::quiet_NaN();
      mocap.send(sample, t_ns);
    }
    if (bad_frames_id > 0) {
      // As `pat-sim faults corrupt-frames` does in process: a short frame, garbage and an unknown id.
      hal::can::CanFrame shorty{};
      shorty.id = static_cast<std::uint16_t>(bad_frames_id);
      shorty.dlc = 3;
      hal::can::CanFrame garbage{};
      garbage.id = static_cast<std::uint16_t>(bad_frames_id);
      garbage.dlc = 8;
      for (std::uint8_t b = 0; b < 8; ++b) garbage.data[b] = static_cast<std::uint8_t>(0xA5 ^ (b * 37));
      hal::can::CanFrame stranger{};
      stranger.id = 0x7E;
      stranger.dlc = 6;
      for (const auto& f : {shorty, garbage, stranger}) actuation.sendRaw(f);
    }
    if (close_can) {
      // The interface is gone: the program's pending receive and its next send fail; nothing more can be served.
      can.close();
      result.error = "the CAN socket was closed (fault can-closed)";
      break;
    }
    if (bus_off_now) {
      // The controller reports bus-off to every socket subscribed to error frames; it is restarted before the next
      // frame (automatic restart), so the replies that follow reach the program.
      can.sendErrorFrame(CAN_ERR_BUSOFF);
      bus_off_now = false;
    }
    actuation.sendReplies(o.lockstep);

    if ((released || watching_hold) && since_release == run_ticks && !stop_sent) {
      app::operatorRequest(o.operator_socket, "status", 2000, result.final_status);
      const bool commanding = result.final_status.find("state: STEP") != std::string::npos ||
                              result.final_status.find("state: HOLD") != std::string::npos;
      if (commanding) actuation.watch();  // the operator's stop
      operatorCommand(o.operator_socket, "stop", 2.0, reply);
      stop_sent = true;
      result.completed = true;
    }
    if (!o.lockstep && stop_sent && since_release > run_ticks + 2000) break;  // real time: 4 s for the stop
  }
  if (result.final_status.empty()) app::operatorRequest(o.operator_socket, "status", 2000, result.final_status);
  for (const PendingResult& p : pending_results) {
    std::string outcome;
    app::operatorRequest(o.operator_socket, "result " + p.sequence, 2000, outcome);
    result.script_log.push_back("script: (line " + std::to_string(o.script[p.action].line) + "): " +
                                o.script[p.action].text + " -> " + outcome);
  }
  result.script_not_done = o.script.size() - next_action;
  result.frames = actuation.framesTaken();
  const auto& bus = actuation.account();
  result.damping_commands = bus.damping_commands;
  result.zero_torque_commands = bus.zero_torque_commands;
  result.other_commands = bus.other_commands;
  result.commands_after_exit = bus.commands_after_exit;
  for (std::size_t j = 0; j < result.exits.size(); ++j) result.exits[j] = bus.exits[j];
  result.frames_lost = actuation.framesLost();
  for (std::size_t j = 0; j < result.motor_mode_at_end.size(); ++j) {
    result.motor_mode_at_end[j] = actuation.motors().motor(static_cast<int>(j)).motorMode();
  }
  result.simulated_time = released ? std::min(sim->time(), o.duration) : 0.0;
  result.fallen = sim->fall().fallen() && sim->fall().fallTime() <= o.duration;
  result.fall_time = sim->fall().fallTime();
  result.self_collisions = sim->selfCollisions().eventCount();
  result.min_capsule_clearance = sim->selfCollisions().minimumClearance();
  for (int i = 0; i < sim->selfCollisions().storedEvents(); ++i) {
    result.max_penetration = std::max(result.max_penetration, sim->selfCollisions().event(i).max_penetration);
  }
  if (!o.out.empty()) {
    table.writeCsv((std::filesystem::path(o.out) / "hil.csv").string());
    JsonSummary j;
    j.set("completed", result.completed);
    j.set("error", result.error);
    j.set("lockstep", o.lockstep);
    j.set("seed", static_cast<long long>(o.seed));
    j.set("push_force_n", o.push_force);
    j.set("fallen", result.fallen);
    j.set("fall_time_s", result.fall_time);
    j.set("self_collisions", static_cast<long long>(result.self_collisions));
    j.set("max_penetration_m", result.max_penetration);
    j.set("min_capsule_clearance_m", result.min_capsule_clearance);
    j.set("ticks", static_cast<long long>(result.ticks));
    j.set("frames", static_cast<long long>(result.frames));
    j.set("firmware_status", result.final_status);
    j.set("stepped", result.stepped);
    j.set("damping_commands", static_cast<long long>(result.damping_commands));
    j.set("commands_after_exit", static_cast<long long>(result.commands_after_exit));
    j.write((std::filesystem::path(o.out) / "hil.json").string());
  }
  return result;
}

}  // namespace rmpwbc::sim
