#include "firmware/app/pat_robot.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "firmware/control/locomotion_config_file.hpp"
#include "hal/alloc/heap_allocation_counter.hpp"
#include "hal/rt/periodic_timer.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "hal/socketcan/socketcan_transport.hpp"
#include "hal/unixcan/unix_can_transport.hpp"

namespace rmpwbc::app {
namespace {

hal::motor::MotorBusSettings busSettings(const RobotConfig& c) {
  hal::motor::MotorBusSettings s;
  s.reply_timeout = std::chrono::microseconds(c.reply_timeout_us);
  return s;
}

template <std::size_t N>
void copyText(std::array<char, N>& out, const char* text) {
  std::snprintf(out.data(), out.size(), "%s", text);
}

template <int N>
void copyVector(std::array<double, N>& out, const Eigen::Matrix<double, N, 1>& v) {
  for (int i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = v[i];
}

// The one place the firmware hands the walking command to the locomotion controller, once per tick on which the
// request changed, on the control thread. The controller shapes it itself each tick (velocity_command.hpp), so the
// simulator and the firmware follow the same command. BipedLocomotionController::setVelocityCommand comes with the
// controller's walking (issue 26): until the controller has it, this compiles to nothing (the robot steps in
// place, and the firmware's own shaper shows what it would follow); once it has it, it is called.
template <typename C>
concept TakesVelocityCommand = requires(C& c, const control::VelocityCommandInput& request) {
  c.setVelocityCommand(request);
};

template <typename C>
void giveControllerVelocityCommand(C& controller, const control::VelocityCommandInput& request) {
  if constexpr (TakesVelocityCommand<C>) {
    controller.setVelocityCommand(request);
  } else {
    static_cast<void>(controller);
    static_cast<void>(request);
  }
}

// "vx 0.30 vy 0.00 wz 0.00" plus what the shaper did: "(vx clamped from 0.8)", "(vy 0.01 inside the deadband)".
void describeApplied(char* out, std::size_t size, const control::VelocityCommandInput& in,
                     const control::ShapedVelocityCommand& t, const control::VelocityCommandStatus& st) {
  int n = std::snprintf(out, size, "applied vx %.2f vy %.2f wz %.2f", t.target_vx, t.target_vy, t.target_yaw_rate);
  const char* names[3] = {"vx", "vy", "wz"};
  const double asked[3] = {in.vx, in.vy, in.yaw_rate};
  const std::uint8_t bits[3] = {control::kAxisVx, control::kAxisVy, control::kAxisYaw};
  bool open = false;
  for (int i = 0; i < 3 && n > 0 && static_cast<std::size_t>(n) < size; ++i) {
    const char* what = (st.clamped_axes & bits[i]) != 0    ? "clamped from"
                       : (st.deadband_axes & bits[i]) != 0 ? "inside the deadband:"
                                                            : nullptr;
    if (what == nullptr) continue;
    n += std::snprintf(out + n, size - static_cast<std::size_t>(n), "%s%s %s %g", open ? "; " : " (", names[i], what,
                       asked[i]);
    open = true;
  }
  if (open && n > 0 && static_cast<std::size_t>(n) < size) {
    std::snprintf(out + n, size - static_cast<std::size_t>(n), ")");
  }
}

}  // namespace

PatRobot::PatRobot(RobotConfig config)
    : config_(std::move(config)),
      controller_config_(control::loadLocomotionConfig(config_.controller_config)),
      controller_(std::make_unique<Controller>()),
      records_(std::make_unique<RecordRing>()),
      commands_(std::make_unique<CommandRing>()),
      results_(std::make_unique<CommandResultRing>()),
      service_(config_, *records_, *commands_, *results_),
      gamepad_(config_.gamepad) {
  teleop_.configure(config_.gamepad, controller_config_.walk, config_.period_us);
  overrun_guard_ = OverrunGuard(OverrunLimits{static_cast<std::uint32_t>(config_.max_missed_deadlines),
                                              static_cast<std::uint32_t>(config_.max_consecutive_overruns)});
  if (const char* error = controller_->setConfig(controller_config_)) {
    throw std::runtime_error(config_.controller_config + ": " + error);
  }
  // The MPC runs on its own thread: its result cannot be applied in the tick that posted the request.
  if (config_.mpc_thread && controller_config_.mpc.enabled && controller_config_.mpc_latency_ticks < 1) {
    throw std::runtime_error(config_.controller_config +
                             ": mpc.latency_ticks must be >= 1 for pat-firmware (the MPC solves on its own thread)");
  }
  // Inline (realtime.mpc_thread = false) exists to measure what the thread saves: the solve then stretches ticks.
  controller_->setMpcExecution(config_.mpc_thread ? control::MpcExecution::kExternal : control::MpcExecution::kInline);
  mpc_.configure(controller_config_.mpc, controller_config_.srb);

  if (config_.can_kind == CanKind::kUnix) {
    auto t = std::make_unique<hal::unixcan::UnixCanTransport>();
    unix_ = t.get();
    transport_ = std::move(t);
  } else {
    auto t = std::make_unique<hal::socketcan::SocketCanTransport>();
    socketcan_ = t.get();
    transport_ = std::move(t);
  }
  hal::can::CanTransport* bus_transport = transport_.get();
  if (config_.loop_mode == LoopMode::kLockstep) {
    lockstep_ = std::make_unique<hal::can::LockstepTransport>(*transport_);
    bus_transport = lockstep_.get();
  }
  bus_ = std::make_unique<hal::motor::MotorBus<kJoints>>(*bus_transport, config_.joints, busSettings(config_));
  safe_off_.setRetryPeriodTicks((static_cast<std::int64_t>(config_.safe_off_retry_ms) * 1000 + config_.period_us - 1) /
                                config_.period_us);
  for (auto& j : commands_out_.joints) j = io::JointCommand{};
}

PatRobot::~PatRobot() {
  gamepad_.stop();
  mpc_.stop();
  service_.stop();
}

std::string PatRobot::startUp(std::string& report) {
  if (std::string e = imu_.open(config_.imu_device, config_.imu_baud); !e.empty()) return e;
  hal::mocap::MocapReceiverSettings mocap_settings;
  mocap_settings.body_id = static_cast<std::uint16_t>(config_.mocap_body_id);
  if (std::string e = mocap_.open(config_.mocap_address, config_.mocap_port, mocap_settings); !e.empty()) return e;
  if (std::string e = service_.open(); !e.empty()) return e;
  service_.setExtraStatus([this] {
    char line[160];
    std::snprintf(line, sizeof line, "mpc_thread: solved %llu, longest solve %.1f us\n",
                  static_cast<unsigned long long>(mpc_.solved()), 1e-3 * static_cast<double>(mpc_.maxSolveNs()));
    return std::string(line) + gamepad_.statusText(hal::rt::MonotonicClock::nowNs());
  });

  hal::rt::RealtimeSettings control;
  control.lock_memory = true;
  control.fifo_priority = config_.control_priority;
  control.cpu = config_.control_cpu;
  control.require = config_.realtime_required;
  const hal::rt::RealtimeReport rt = hal::rt::configureRealtime(control);
  report = "control thread: " + rt.summary();
  if (!rt.acceptable(control)) return "real-time set-up failed and realtime.required = true:\n" + rt.summary();

  hal::rt::RealtimeSettings worker;
  worker.fifo_priority = config_.mpc_priority;
  worker.cpu = config_.mpc_cpu;
  if (config_.mpc_thread) {
    report += "\nMPC thread: " + mpc_.start(worker, std::chrono::microseconds(100));
  } else {
    report += "\nMPC: inline in the control tick (realtime.mpc_thread = false)";
  }
  service_.start();
  gamepad_.start();
  report += TakesVelocityCommand<Controller> ? "\nwalking command: handed to the controller (setVelocityCommand)"
                                             : "\nwalking command: shaped and logged here; the controller has no "
                                               "setVelocityCommand yet, so Pat steps in place";
  return {};
}

bool PatRobot::busActive() const { return bus_open_; }

// The controller's clock this tick, computed as the controller computes it from the sensor frame's timestamp
// (1e-9 x ticks-in-STEP x period in ns), so that a request's valid_until is compared with the same number on both
// sides, to the last bit.
double PatRobot::controllerTime() const {
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.period_us) * 1000;
  return 1e-9 * static_cast<double>((tick_ - state_entry_tick_) * period_ns);
}

double PatRobot::secondsInState() const {
  return static_cast<double>(tick_ - state_entry_tick_) * 1e-6 * config_.period_us;
}

int PatRobot::run(const std::atomic<int>& stop_signal) {
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.period_us) * 1000;
  hal::rt::PeriodicTimer timer{std::chrono::nanoseconds(period_ns)};
  allocations_at_start_ = hal::alloc::threadHeapAllocations();
  timer.start();
  while (true) {
    const bool shutdown = stop_signal.load(std::memory_order_relaxed) != 0;
    if (config_.loop_mode == LoopMode::kRealtime) {
      const hal::rt::PeriodicTimer::Wake wake = timer.waitNext();
      record_.wake_latency_ns = wake.woke_ns - wake.scheduled_ns;
      record_.overrun = wake.overrun;
      record_.missed_deadlines = wake.missed;
      checkDeadline(wake.overrun, wake.missed);
      tick(wake.scheduled_ns, shutdown);
    } else {
      // Lockstep: time is the simulator's (one period per tick). Without a bus there is nothing to step with, so
      // idle at the nominal rate instead of spinning; likewise with a failed bus (the retried off sequence), which
      // may have no simulator left to pace it.
      if (!busActive() || bus_->state() == hal::motor::MotorBusState::kFault) {
        std::this_thread::sleep_for(std::chrono::nanoseconds(period_ns));
      }
      record_.wake_latency_ns = 0;
      record_.overrun = false;
      record_.missed_deadlines = 0;
      tick(tick_ * period_ns, shutdown);
    }
    if (shutdown && lifecycle_.state() == LifecycleState::kOff) break;
  }
  // The service takes the last ticks' records (the final OFF transition among them) before anyone reads the status.
  service_.stop();
  return 0;
}

void PatRobot::checkDeadline(bool overrun, std::uint32_t missed) {
  const OverrunVerdict verdict = overrun_guard_.update(overrun, missed);
  if (verdict != OverrunVerdict::kGapTooLong && verdict != OverrunVerdict::kPersistentOverrun) return;
  // Only where the motors hold stiffness: in HOLD and STEP a gap leaves them executing a stale command.
  const LifecycleState s = lifecycle_.state();
  if (s != LifecycleState::kHold && s != LifecycleState::kStep) return;
  if (verdict == OverrunVerdict::kGapTooLong) {
    std::snprintf(reason_buffer_.data(), reason_buffer_.size(),
                  "tick overran its deadline: %u deadlines (%u ms) missed, more than %u", missed,
                  missed * static_cast<std::uint32_t>(config_.period_us) / 1000u,
                  overrun_guard_.limits().max_missed_deadlines);
  } else {
    std::snprintf(reason_buffer_.data(), reason_buffer_.size(),
                  "tick overran its deadline: %u consecutive overruns, more than %u",
                  overrun_guard_.consecutiveOverruns(), overrun_guard_.limits().max_consecutive_overruns);
  }
  lifecycle_.fault(tick_, reason_buffer_.data());
}

void PatRobot::tick(std::int64_t now_ns, bool shutdown) {
  now_ns_ = now_ns;
  command_result_.command = OperatorCommand::kNone;
  const std::int64_t t0 = hal::rt::MonotonicClock::nowNs();
  controller_fault_flags_ = 0;
  readSensors(now_ns);
  const std::int64_t t1 = hal::rt::MonotonicClock::nowNs();

  takeOperatorCommand();
  takeGamepad();
  if (shutdown && !shutting_down_) {
    shutting_down_ = true;
    // SIGINT/SIGTERM: damping, then exit motor mode, then exit. Only a robot whose motors are on needs damping.
    const LifecycleState s = lifecycle_.state();
    if (s == LifecycleState::kConnect) {
      goOff("signal: shutting down");
    } else if (motorsEnabled(s) && s != LifecycleState::kStop && s != LifecycleState::kDamping) {
      lifecycle_.advance(LifecycleState::kStop, tick_, "signal: shutting down");
    }
  }
  // A shutdown ends a retried off sequence after its first attempt: the process exits, and says that the motors
  // were not confirmed off.
  if (shutting_down_ && safe_off_.retrying()) abandonSafeOff("shutdown");
  if (lifecycle_.transitions() != seen_transitions_) {
    seen_transitions_ = lifecycle_.transitions();
    enterState();
  }
  switch (lifecycle_.state()) {
    case LifecycleState::kOff: break;
    case LifecycleState::kConnect: actConnect(); break;
    case LifecycleState::kEnable: actEnable(); break;
    case LifecycleState::kHold: actHold(); break;
    case LifecycleState::kStep: actStep(); break;
    case LifecycleState::kStop: actDamping(true); break;
    case LifecycleState::kDamping: actDamping(false); break;
  }
  const std::int64_t t2 = hal::rt::MonotonicClock::nowNs();
  if (busActive() && bus_->state() == hal::motor::MotorBusState::kActive) {
    if (bus_->write(commands_out_) == hal::motor::MotorBusStatus::kBusError) lifecycle_.fault(tick_, "bus error");
  }
  const std::int64_t t3 = hal::rt::MonotonicClock::nowNs();
  record_.read_ns = t1 - t0;
  record_.control_ns = t2 - t1;
  record_.write_ns = t3 - t2;
  record_.total_ns = t3 - t0;
  publishRecord();
  ++tick_;
}

void PatRobot::readSensors(std::int64_t now_ns) {
  sensors_.timestamp_ns = now_ns;
  sensors_.fault_flags &= ~(io::kFaultImuStale | io::kFaultImuInvalid | io::kFaultMocapStale | io::kFaultMocapInvalid);
  const hal::motor::MotorBusState bus_state = bus_->state();
  if (busActive() && (bus_state == hal::motor::MotorBusState::kActive || bus_state == hal::motor::MotorBusState::kFault)) {
    const hal::motor::MotorBusStatus status = bus_->read(sensors_);
    if (status == hal::motor::MotorBusStatus::kBusError) {
      lifecycle_.fault(tick_, "bus error");
    } else if (lifecycle_.state() == LifecycleState::kHold || lifecycle_.state() == LifecycleState::kStep) {
      const auto& d = bus_->diagnostics();
      for (int j = 0; j < kJoints; ++j) {
        const auto& m = config_.joints[static_cast<std::size_t>(j)];
        if (d.consecutive_stale[static_cast<std::size_t>(j)] >= static_cast<std::uint32_t>(config_.max_stale_ticks)) {
          std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "motor %u (%s) stopped answering",
                        m.motor_id, m.joint_name);
          lifecycle_.fault(tick_, reason_buffer_.data());
          break;
        }
        if (d.error_code[static_cast<std::size_t>(j)] != 0) {
          std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "motor %u (%s) reported error code %u",
                        m.motor_id, m.joint_name, d.error_code[static_cast<std::size_t>(j)]);
          lifecycle_.fault(tick_, reason_buffer_.data());
          break;
        }
      }
    }
  }
  // Lockstep: the simulator writes one IMU packet and one mocap datagram per control period it ran; wait for
  // this period's so that the sample used is always the same one (the serial line delivers asynchronously).
  // A stream that has gone stale is not waited for any more (its loss is being handled, not awaited).
  const bool wait = config_.loop_mode == LoopMode::kLockstep && lockstep_ && busActive();
  const std::int64_t wait_us = static_cast<std::int64_t>(config_.lockstep_timeout_ms) * 1000;
  const std::int64_t imu_stale_ns = static_cast<std::int64_t>(config_.imu_stale_ms) * 1'000'000;
  const std::int64_t mocap_stale_ns = static_cast<std::int64_t>(config_.mocap_stale_ms) * 1'000'000;
  // The wait is bounded as a whole (lockstep_timeout_ms of this thread's clock) and ends on a port error: a
  // pseudo-terminal whose simulator died polls readable (hang-up) for ever while reading nothing, and the tick's
  // own time does not advance to make the stream stale, so without both the tick would spin at the control
  // thread's priority and never see SIGTERM.
  const std::int64_t wait_end_ns = hal::rt::MonotonicClock::nowNs() + wait_us * 1000;
  const auto wait_left_us = [wait_end_ns] { return (wait_end_ns - hal::rt::MonotonicClock::nowNs()) / 1000; };
  record_.imu_fresh = false;
  if (wait && imu_.sampleAgeNs(now_ns) <= imu_stale_ns) {
    while (imu_.packets() < lockstep_->syncs() && wait_left_us() > 0 && imu_.waitReadable(wait_left_us())) {
      const hal::imu::ImuPollStatus st = imu_.poll(now_ns, sensors_.imu);
      if (st == hal::imu::ImuPollStatus::kNewSample) record_.imu_fresh = true;
      if (st == hal::imu::ImuPollStatus::kPortError) break;
    }
  } else if (imu_.poll(now_ns, sensors_.imu) == hal::imu::ImuPollStatus::kNewSample) {
    record_.imu_fresh = true;
  }
  record_.mocap_fresh = false;
  if (wait && mocap_.sampleAgeNs(now_ns) <= mocap_stale_ns) {
    const auto received = [this] { return mocap_.receiver().accepted() + mocap_.receiver().rejected(); };
    while (received() < lockstep_->syncs() && wait_left_us() > 0 && mocap_.waitReadable(wait_left_us())) {
      const hal::mocap::MocapPollStatus st = mocap_.poll(now_ns, sensors_.mocap);
      if (st == hal::mocap::MocapPollStatus::kNewSample) record_.mocap_fresh = true;
      if (st == hal::mocap::MocapPollStatus::kSocketError) break;
    }
  } else if (mocap_.poll(now_ns, sensors_.mocap) == hal::mocap::MocapPollStatus::kNewSample) {
    record_.mocap_fresh = true;
  }
  if (imu_.sampleAgeNs(now_ns) > imu_stale_ns) sensors_.fault_flags |= io::kFaultImuStale;
  if (config_.mocap_required && mocap_.sampleAgeNs(now_ns) > mocap_stale_ns) sensors_.fault_flags |= io::kFaultMocapStale;
  sensors_.mocap.valid = mocap_.sampleAgeNs(now_ns) <= mocap_stale_ns && sensors_.mocap.valid;
  // The held robot needs neither; stepping needs both.
  if (lifecycle_.state() == LifecycleState::kStep) {
    if ((sensors_.fault_flags & io::kFaultImuStale) != 0) {
      std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "IMU stale: no valid sample for more than %d ms",
                    config_.imu_stale_ms);
      lifecycle_.fault(tick_, reason_buffer_.data());
    } else if ((sensors_.fault_flags & io::kFaultMocapStale) != 0) {
      std::snprintf(reason_buffer_.data(), reason_buffer_.size(),
                    "motion capture stale: no valid packet for more than %d ms", config_.mocap_stale_ms);
      lifecycle_.fault(tick_, reason_buffer_.data());
    }
  }
}

void PatRobot::takeOperatorCommand() {
  OperatorMessage m;
  if (!commands_->pop(m)) return;
  const double held = secondsInState();
  const bool ramp_done = lifecycle_.state() == LifecycleState::kHold && ramp_.done(held);
  const LifecycleState before = lifecycle_.state();
  const char* refusal = lifecycle_.request(m.command, tick_, ramp_done);
  if (refusal == nullptr && m.command == OperatorCommand::kStep && before == LifecycleState::kStep) {
    // `step` in STEP: back to stepping in place.
    if (velocity_source_.source() != CommandSource::kNone) {
      velocity_source_.stepInPlace();
      teleop_events_.add(tick_, "pat-ctl step: walking command dropped, stepping in place");
    }
  }
  bool described = false;
  if (refusal == nullptr && m.command == OperatorCommand::kWalk) {
    takeWalkCommand(m, refusal);
    described = refusal == nullptr;
  }
  if (refusal == nullptr && m.command == OperatorCommand::kZero) {
    // OFF: the bus is closed; open it for the one frame (the motor is then busy for about 1.5 s).
    refusal = "set-zero failed: CAN transport not available";
    const bool opened = unix_ != nullptr ? unix_->connect(config_.can_target).ok
                                         : socketcan_->open(config_.can_target).ok();
    if (opened) {
      bus_->configure();
      if (bus_->setZero(m.joint) == hal::motor::MotorBusStatus::kOk) refusal = nullptr;
      if (unix_ != nullptr) unix_->close(); else socketcan_->close();
    }
  }
  if (refusal == nullptr && m.command == OperatorCommand::kOff) {
    // The operator's `off` also ends a retried off sequence (the operator has decided to handle the motors).
    if (safe_off_.retrying()) safe_off_.abandon();
    goOff("operator: off");
  }
  command_result_.command = m.command;
  command_result_.sequence = m.sequence;
  if (described) return;  // takeWalkCommand wrote what was applied
  if (refusal == nullptr) {
    copyText(command_result_.text, "accepted");
  } else {
    std::snprintf(command_result_.text.data(), command_result_.text.size(), "refused: %s", refusal);
  }
}

// pat-ctl walk in STEP: the request on the controller's clock, answered with what the controller's shaper will make
// of it (the target after the deadband and the limits).
void PatRobot::takeWalkCommand(const OperatorMessage& m, const char*& refusal) {
  if (!step_commanded_) {
    refusal = "not stepping yet (the controller starts stepping step.start_delay after STEP)";
    return;
  }
  const double now = controllerTime();
  const double valid_until = std::isinf(m.duration) ? m.duration : now + m.duration;
  const control::VelocityCommandInput request{m.vx, m.vy, m.wz, valid_until};
  refusal = velocity_source_.walk(request, teleop_.output().commanding);
  if (refusal != nullptr) return;
  control::VelocityCommandStatus st;
  const control::ShapedVelocityCommand target = control::velocityCommandTarget(controller_config_.walk, request, now, st);
  describeApplied(command_result_.text.data(), command_result_.text.size(), request, target, st);
  if (std::isinf(m.duration)) {
    teleop_events_.add(tick_, "pat-ctl walk %g %g %g until replaced: %s", m.vx, m.vy, m.wz,
                       command_result_.text.data());
  } else {
    teleop_events_.add(tick_, "pat-ctl walk %g %g %g for %g s: %s", m.vx, m.vy, m.wz, m.duration,
                       command_result_.text.data());
  }
}

// The gamepad's latest snapshot, once per tick: its meaning (gamepad_teleop.hpp), its events in the log, its
// buttons as lifecycle requests, and the configured reaction when it is lost while it commands.
void PatRobot::takeGamepad() {
  static_cast<void>(gamepad_.take());  // the latest snapshot, if a newer one arrived; its age says whether it is fresh
  const GamepadSnapshot& snap = gamepad_.latest();
  const GamepadTeleopOutput& pad = teleop_.update(snap, tick_, hal::rt::MonotonicClock::nowNs());
  if (config_.gamepad.kind == GamepadDeviceKind::kNone) return;
  if (pad.connected_now) teleop_events_.add(tick_, "gamepad connected: %s", snap.name.data());
  if (pad.disconnected_now) {
    teleop_events_.add(tick_, "gamepad disconnected (%llu so far)", static_cast<unsigned long long>(snap.disconnects));
  }
  if (pad.fault_now) {
    teleop_events_.add(tick_, "gamepad: garbage in the event stream (%llu faults): the dead-man must be pressed again",
                       static_cast<unsigned long long>(snap.faults));
  }
  const LifecycleState s = lifecycle_.state();
  const bool in_step = s == LifecycleState::kStep;
  // Lost while commanding the robot: zero velocity (velocity_source_ does it in actStep), then the reaction.
  if (pad.loss != TeleopLoss::kNone && in_step && velocity_source_.source() == CommandSource::kGamepad) {
    const bool lost = pad.loss != TeleopLoss::kReleased;
    const GamepadLossReaction on_loss = lost ? config_.gamepad.on_loss : GamepadLossReaction::kStep;
    const char* reaction = on_loss == GamepadLossReaction::kStep   ? "zero velocity, stepping in place"
                           : on_loss == GamepadLossReaction::kStop ? "zero velocity, stop"
                                                                   : "zero velocity, damping";
    if (pad.loss == TeleopLoss::kStale) {
      teleop_events_.add(tick_, "gamepad: %s (no report from its reader for %lld ms): %s", toString(pad.loss),
                         static_cast<long long>(teleop_.reportAgeNs() / 1'000'000), reaction);
    } else if (pad.loss == TeleopLoss::kSilent) {
      teleop_events_.add(tick_, "gamepad: %s (no event for %lld ms with the dead-man held): %s", toString(pad.loss),
                         static_cast<long long>(teleop_.ticksSinceEvent(tick_) * config_.period_us / 1000), reaction);
    } else {
      teleop_events_.add(tick_, "gamepad: %s: %s", toString(pad.loss), reaction);
    }
    if (on_loss == GamepadLossReaction::kStop) {
      static_cast<void>(lifecycle_.request(OperatorCommand::kStop, tick_, false, "gamepad lost"));
    } else if (on_loss == GamepadLossReaction::kDamp) {
      static_cast<void>(lifecycle_.request(OperatorCommand::kDamp, tick_, false, "gamepad lost"));
    }
  }
  // Buttons: damp before stop before step (the safest wins when two come in one tick).
  const bool ramp_done = s == LifecycleState::kHold && ramp_.done(secondsInState());
  OperatorCommand button = OperatorCommand::kNone;
  if (pad.damp) button = OperatorCommand::kDamp;
  else if (pad.stop) button = OperatorCommand::kStop;
  else if (pad.step) button = OperatorCommand::kStep;
  if (button == OperatorCommand::kNone) return;
  if (button == OperatorCommand::kStep && in_step) {
    teleop_events_.add(tick_, "gamepad step: already stepping (release the dead-man to step in place)");
    return;
  }
  const char* refusal = lifecycle_.request(button, tick_, ramp_done, "gamepad");
  if (refusal == nullptr) {
    teleop_events_.add(tick_, "gamepad %s: accepted", toString(button));
  } else {
    teleop_events_.add(tick_, "gamepad %s: refused: %s", toString(button), refusal);
  }
}

void PatRobot::actConnect() {
  bool opened = false;
  if (unix_ != nullptr) {
    const hal::unixcan::UnixCanResult r = unix_->connect(config_.can_target);
    opened = r.ok;
    if (!opened) copyText(reason_buffer_, r.message.c_str());
  } else {
    // Only the motors' replies (id 0) reach the socket: the kernel drops other traffic before the tick sees it.
    hal::socketcan::SocketCanOptions can_options;
    can_options.accept_only_id = 0;
    const hal::socketcan::OpenResult r = socketcan_->open(config_.can_target, can_options);
    opened = r.ok();
    if (!opened) copyText(reason_buffer_, r.message.c_str());
  }
  if (!opened) {
    lifecycle_.failStartup(tick_, reason_buffer_.data());
    return;
  }
  bus_open_ = true;
  std::array<bool, kJoints> answered{};
  bus_->configure();
  const hal::motor::MotorBusStatus status =
      bus_->probe(std::chrono::microseconds(static_cast<std::int64_t>(config_.connect_timeout_ms) * 1000), answered);
  if (status == hal::motor::MotorBusStatus::kOk) {
    lifecycle_.advance(LifecycleState::kEnable, tick_, "all motors answered");
    return;
  }
  // Name every missing motor: the operator walks to the robot with this list.
  int n = std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "%s",
                        status == hal::motor::MotorBusStatus::kBusError ? "bus error during connect; missing:"
                                                                         : "motors did not answer:");
  for (int j = 0; j < kJoints && n > 0 && n < static_cast<int>(reason_buffer_.size()); ++j) {
    if (answered[static_cast<std::size_t>(j)]) continue;
    const auto& m = config_.joints[static_cast<std::size_t>(j)];
    n += std::snprintf(reason_buffer_.data() + n, reason_buffer_.size() - static_cast<std::size_t>(n), " %u (%s)",
                       m.motor_id, m.joint_name);
  }
  lifecycle_.failStartup(tick_, reason_buffer_.data());
  goOff(nullptr);
}

void PatRobot::actEnable() {
  for (auto& j : commands_out_.joints) j = io::JointCommand{};  // zero torque until HOLD commands the ramp
  if (bus_->activate() != hal::motor::MotorBusStatus::kOk) {
    lifecycle_.fault(tick_, "bus error");
    return;
  }
  lifecycle_.advance(LifecycleState::kHold, tick_, "motors enabled, holding");
}

// What entering a state means, run on the first tick in it (whatever caused the transition).
void PatRobot::enterState() {
  state_entry_tick_ = tick_;
  // The walking command belongs to one stay in STEP: a new one starts stepping in place, leaving it drops it.
  if (velocity_source_.source() != CommandSource::kNone) {
    teleop_events_.add(tick_, "walking command dropped (%s -> %s)", toString(velocity_source_.source()),
                       toString(lifecycle_.state()));
  }
  velocity_source_.reset();
  switch (lifecycle_.state()) {
    case LifecycleState::kHold: {
      std::array<double, kJoints> from{};
      for (int j = 0; j < kJoints; ++j) from[static_cast<std::size_t>(j)] = sensors_.joint_position[j];
      ramp_.start(from, config_.hold_posture, config_.hold_duration);
      break;
    }
    case LifecycleState::kStep:
      // A fresh start of the controller: it initialises itself from this tick's sensors (controller time 0).
      controller_->setConfig(controller_config_);
      controller_->resetSafety();
      step_commanded_ = false;
      break;
    default: break;
  }
}

void PatRobot::actHold() {
  const double t = secondsInState();
  std::array<double, kJoints> q_des{}, qd_des{};
  ramp_.sample(t, q_des, qd_des);
  for (int j = 0; j < kJoints; ++j) {
    io::JointCommand& c = commands_out_.joints[static_cast<std::size_t>(j)];
    c.q_des = q_des[static_cast<std::size_t>(j)];
    c.qd_des = qd_des[static_cast<std::size_t>(j)];
    c.kp = config_.hold_kp;
    c.kd = config_.hold_kd;
    c.tau_ff = 0.0;
    c.enable = true;
  }
}

void PatRobot::actStep() {
  const std::int64_t k = tick_ - state_entry_tick_;
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.period_us) * 1000;
  sensors_.timestamp_ns = k * period_ns;
  // Time as the simulator counts it (ticks times the period in seconds), so both give the command on one tick.
  const double period_s = 1e-6 * config_.period_us;
  if (!step_commanded_ && static_cast<double>(k) * period_s >= config_.step_start_delay) {
    controller_->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
    step_commanded_ = true;
  }
  if (step_commanded_) handVelocityCommand();
  exchangeMpc();
  if (lifecycle_.state() != LifecycleState::kStep) return;  // the MPC thread failed
  controller_->update(sensors_, commands_out_);
  controller_fault_flags_ = controller_->checkedSensors().fault_flags;
  if (const auto* request = controller_->newMpcRequest()) static_cast<void>(mpc_.post(*request));
  const auto& st = controller_->status();
  if (st.safety != safety::SafetyState::kRunning) {
    std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "controller safety stop: %s", safety::toString(st.fault));
    lifecycle_.fault(tick_, reason_buffer_.data());
  }
}

// The walking command of this tick: who commands (velocity_command_source.hpp) and the request handed to the
// controller when it changed; the controller shapes it (its status says what Pat follows).
void PatRobot::handVelocityCommand() {
  const double now = controllerTime();
  const GamepadTeleopOutput& pad = teleop_.output();
  // While the pad commands, its request is renewed every tick for gamepad.timeout_ms: the firmware judges the pad
  // (and hands zero the tick it stops); the controller's own timeout is the second line of defence.
  const double pad_valid_until = now + teleop_.timeoutSeconds();
  if (velocity_source_.update(pad, pad_valid_until, now)) {
    giveControllerVelocityCommand(*controller_, velocity_source_.request());
    ++velocity_requests_;
  }
  switch (velocity_source_.event()) {
    case SourceEvent::kPadTookOver:
      teleop_events_.add(tick_, "gamepad: dead-man pressed: the pad commands the velocity");
      break;
    case SourceEvent::kPadTookFromCtl:
      teleop_events_.add(tick_, "gamepad: dead-man pressed: the pad takes the command from pat-ctl walk");
      break;
    case SourceEvent::kCtlExpired:
      teleop_events_.add(tick_, "pat-ctl walk expired: the controller ramps to zero, stepping in place");
      break;
    case SourceEvent::kPadStopped:  // said by takeGamepad with the reason (a pad lost outside STEP never commanded)
    case SourceEvent::kNone: break;
  }
}

void PatRobot::exchangeMpc() {
  control::MpcResult result;
  while (mpc_.take(result)) controller_->offerMpcResult(result);
  if (config_.loop_mode != LoopMode::kLockstep) return;
  // Lockstep: the result is due this tick; wait for it (the simulator waits for us), so the run is the
  // in-process run whatever the MPC thread's speed.
  const std::int64_t deadline = hal::rt::MonotonicClock::nowNs() + static_cast<std::int64_t>(config_.lockstep_timeout_ms) * 1'000'000;
  while (controller_->mpcResultAwaited()) {
    if (mpc_.take(result)) {
      controller_->offerMpcResult(result);
      continue;
    }
    if (hal::rt::MonotonicClock::nowNs() > deadline) {
      lifecycle_.fault(tick_, "MPC thread did not answer in time");
      return;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
}

void PatRobot::setDampingCommands() {
  for (int j = 0; j < kJoints; ++j) {
    io::JointCommand& c = commands_out_.joints[static_cast<std::size_t>(j)];
    c.q_des = sensors_.joint_position[j];
    c.qd_des = 0.0;
    c.kp = 0.0;
    c.kd = config_.damping_kd;
    c.tau_ff = 0.0;
    c.enable = true;
  }
}

void PatRobot::actDamping(bool is_stop) {
  if (bus_->state() == hal::motor::MotorBusState::kFault) {
    actSafeOff();
    return;
  }
  setDampingCommands();
  if (secondsInState() < config_.damping_duration) return;
  // Zero torque, then exit motor mode, per motor; their replies are read before the bus closes.
  bus_->deactivate();
  bus_->collectReplies(std::chrono::microseconds(config_.reply_timeout_us));
  for (auto& j : commands_out_.joints) j = io::JointCommand{};
  goOff(is_stop ? "stopped: motors off" : nullptr);
}

// The bus failed while the motors may be in motor mode. Nothing can be commanded (no damping: it needs the
// replies), and a single off sequence sent into a bus that is still off is lost, leaving MIT-mode motors on
// their last command (they have no command timeout). So the off sequence is retried at a bounded rate until
// every motor has answered it (hal/motor/safe_off_recovery.hpp), the robot staying in DAMPING with the fault
// latched; then OFF. The operator's `off` or a shutdown ends it earlier, saying so.
void PatRobot::actSafeOff() {
  if (!safe_off_.retrying()) {
    safe_off_.start();
    commands_out_.joints.fill(io::JointCommand{});  // what is sent: zero torque (the tick log shows it)
  }
  if (safe_off_.update(*bus_) == hal::motor::SafeOffPhase::kConfirmed) {
    closeBus();
    std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "all %d motors confirmed off after %u attempt%s",
                  kJoints, safe_off_.attempts(), safe_off_.attempts() == 1 ? "" : "s");
    lifecycle_.advanceWithDetail(LifecycleState::kOff, tick_, reason_buffer_.data());
    return;
  }
  // Lockstep: a tick without a frame sends no SYNC, and the simulator's time would stand still between attempts
  // (the bus-off it emulates would never end). End the period explicitly; on the robot this decorator is absent.
  if (lockstep_ && !lockstep_->pendingSync()) static_cast<void>(lockstep_->flush());
}

void PatRobot::abandonSafeOff(const char* why) {
  safe_off_.abandon();
  closeBus();
  std::snprintf(reason_buffer_.data(), reason_buffer_.size(), "%s before the motors confirmed off (%d/%d, %u attempts)",
                why, safe_off_.confirmedCount(), kJoints, safe_off_.attempts());
  lifecycle_.advanceWithDetail(LifecycleState::kOff, tick_, reason_buffer_.data());
}

void PatRobot::goOff(const char* reason) {
  closeBus();
  if (lifecycle_.state() != LifecycleState::kOff) {
    lifecycle_.advance(LifecycleState::kOff, tick_, reason != nullptr ? reason : lifecycle_.reason());
  }
}

void PatRobot::closeBus() {
  if (bus_open_) {
    if (lockstep_) {
      if (lockstep_->pendingSync()) lockstep_->flush();  // the last frames (exit motor mode) must reach it too
      lockstep_->reset();
    }
    if (unix_ != nullptr) unix_->close(); else socketcan_->close();
    bus_open_ = false;
  }
}

void PatRobot::publishRecord() {
  TickLogRecord& r = record_;
  r.tick = static_cast<std::uint64_t>(tick_);
  r.time_ns = now_ns_;
  r.state = lifecycle_.state();
  r.fault_latched = lifecycle_.faultLatched();
  copyText(r.reason, lifecycle_.reason());
  if (r.transitions != lifecycle_.transitions()) {
    r.transitions = lifecycle_.transitions();
    r.history = lifecycle_.history();
  }
  r.control_thread_allocations = hal::alloc::threadHeapAllocations() - allocations_at_start_;
  copyVector<kJoints>(r.q, sensors_.joint_position);
  copyVector<kJoints>(r.qd, sensors_.joint_velocity);
  copyVector<kJoints>(r.tau, sensors_.joint_torque);
  for (int j = 0; j < kJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    r.joint_fault[i] = sensors_.joint_fault[j];
    const io::JointCommand& c = commands_out_.joints[i];
    r.q_des[i] = c.q_des;
    r.qd_des[i] = c.qd_des;
    r.kp[i] = c.kp;
    r.kd[i] = c.kd;
    r.tau_ff[i] = c.tau_ff;
  }
  // The drivers' bits, and on a tick the controller ran the bits its sensor monitor added.
  r.fault_flags = sensors_.fault_flags | controller_fault_flags_;
  const Eigen::Quaterniond& q = sensors_.imu.orientation;
  r.imu_quaternion = {q.w(), q.x(), q.y(), q.z()};
  copyVector<3>(r.imu_gyro, sensors_.imu.angular_velocity);
  copyVector<3>(r.imu_accel, sensors_.imu.linear_acceleration);
  copyVector<3>(r.mocap_position, sensors_.mocap.position);
  copyVector<3>(r.mocap_velocity, sensors_.mocap.velocity);
  if (lifecycle_.state() == LifecycleState::kStep || lifecycle_.state() == LifecycleState::kDamping) {
    const auto& st = controller_->status();
    r.gait_phase = static_cast<std::uint8_t>(st.phase);
    r.safety_state = static_cast<std::uint8_t>(st.safety);
    r.safety_reason = static_cast<std::uint8_t>(st.fault);
    copyVector<3>(r.estimated_base_position, controller_->stateEstimate().base_position);
    copyVector<3>(r.estimated_base_velocity, controller_->stateEstimate().base_velocity);
    r.min_collision_distance = st.min_collision_distance;
    r.mpc_sequence = st.mpc_sequence;
    r.mpc_late_results = st.mpc_late_results;
    const Eigen::Matrix3d& R = controller_->stateEstimate().base_rotation;
    for (int i = 0; i < 9; ++i) r.estimated_base_rotation[static_cast<std::size_t>(i)] = R(i / 3, i % 3);
    for (std::size_t f = 0; f < 2; ++f) {
      r.in_contact[f] = st.in_contact[f];
      copyVector<3>(r.mpc_force[f], st.mpc_force[f]);
      copyVector<3>(r.wbc_force[f], st.wbc_force[f]);
      copyVector<3>(r.footstep_target[f], st.swing_target[f]);
    }
    r.footstep_planned = st.footstep_planned;
    r.footstep_clamped = st.footstep_clamped;
    r.mpc_status = static_cast<std::uint8_t>(st.mpc);
    r.active_collision_rmps = st.active_collision_rmps;
    r.qp_iterations = st.qp_iterations;
  }
  const auto& d = bus_->diagnostics();
  r.frames_sent = d.frames_sent;
  r.replies_received = d.replies_received;
  r.frames_received = d.replies_received + d.unknown_id_frames + d.malformed_frames;
  r.stale_joint_reads = d.stale_joint_reads;
  r.clamped_commands = d.clamped_commands;
  r.transport_errors = d.transport_errors;
  r.unknown_id_frames = d.unknown_id_frames;
  r.malformed_frames = d.malformed_frames;
  for (std::size_t j = 0; j < static_cast<std::size_t>(kJoints); ++j) {
    r.consecutive_stale[j] = d.consecutive_stale[j];
    r.stale_reads_per_motor[j] = d.stale_reads[j];
    r.clamped_per_motor[j] = d.clamped[j];
    r.velocity_saturated_per_motor[j] = d.velocity_saturated[j];
  }
  r.safe_off_phase = safe_off_.phase();
  r.safe_off_attempts = safe_off_.attempts();
  r.safe_off_confirmed = static_cast<std::uint8_t>(safe_off_.confirmedCount());
  r.imu_packets = imu_.packets();
  r.imu_rejected = imu_.rejectedPackets();
  r.mocap_accepted = mocap_.receiver().accepted();
  r.mocap_rejected = mocap_.receiver().rejected();
  r.mocap_lost = mocap_.receiver().lostPackets();

  const bool stepping = lifecycle_.state() == LifecycleState::kStep;
  const control::VelocityCommandInput& request = velocity_source_.request();
  // What the controller follows: its own shaping of the request (the simulator's and the robot's alike).
  const control::ShapedVelocityCommand& shaped = controller_->status().walk;
  const control::VelocityCommandStatus& shaping = controller_->status().walk_status;
  r.command_source = static_cast<std::uint8_t>(velocity_source_.source());
  r.command_request = stepping ? std::array<double, 3>{request.vx, request.vy, request.yaw_rate}
                               : std::array<double, 3>{};
  r.command_valid_until = stepping ? request.valid_until : 0.0;
  r.command_shaped = stepping ? std::array<double, 3>{shaped.vx, shaped.vy, shaped.yaw_rate}
                              : std::array<double, 3>{};
  r.command_clamped_axes = stepping ? shaping.clamped_axes : 0;
  r.command_deadband_axes = stepping ? shaping.deadband_axes : 0;
  r.command_stale = stepping && shaping.stale;
  r.command_ramping = stepping && shaping.ramping;
  r.velocity_requests = velocity_requests_;
  const GamepadTeleopOutput& pad = teleop_.output();
  const GamepadSnapshot& snap = gamepad_.latest();
  r.pad_state = static_cast<std::uint8_t>(pad.state);
  r.pad_deadman = snap.deadman_held;
  r.pad_request = {pad.vx, pad.vy, pad.wz};
  r.pad_frames = snap.frames;
  r.pad_faults = snap.faults;
  r.pad_disconnects = snap.disconnects;
  r.pad_report_age_ns = teleop_.reportAgeNs();
  r.pad_event_age_ticks = teleop_.ticksSinceEvent(tick_);
  if (r.teleop_events != teleop_events_.count()) {
    r.teleop_events = teleop_events_.count();
    r.teleop_history = teleop_events_.history();
  }
  records_->push(r);
  // After the record: once the operator has the result, status shows this tick or a later one.
  if (command_result_.command != OperatorCommand::kNone) results_->push(command_result_);
}

}  // namespace rmpwbc::app
