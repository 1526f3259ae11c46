// pat-motor-emulator: Pat's six emulated MIT-mode motor controllers on a real SocketCAN interface, so that the
// robot firmware can run against "motors" on a kernel CAN stack (the kernel test bench, a desktop with vcan).
// See --help and docs/simulator.md. The emulator is a host program: it uses the wall clock and signals; the
// motors' model and the joints' integration are the simulator's (sim_host/motors).
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <time.h>

#include "hal/motor/joint_mapping.hpp"
#include "hal/rt/periodic_timer.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "hal/socketcan/can_error_frame.hpp"
#include "hal/socketcan/socketcan_transport.hpp"
#include "sim_host/cli/pat_motor_emulator/imu_pty_streamer.hpp"
#include "sim_host/cli/pat_motor_emulator/motor_emulator_options.hpp"
#include "sim_host/motors/emulated_motor_set.hpp"
#include "sim_host/motors/rigid_joint_load.hpp"

namespace {

using rmpwbc::hal::can::CanStatus;
constexpr int kJoints = rmpwbc::hal::motor::kPatJointCount;

volatile std::sig_atomic_t g_stop = 0;
void requestStop(int /*signal*/) { g_stop = 1; }

void sleepMs(long ms) {
  timespec wait{ms / 1000, (ms % 1000) * 1'000'000};
  ::nanosleep(&wait, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  namespace app = rmpwbc::sim::app;
  namespace motors = rmpwbc::sim::motors;
  namespace socketcan = rmpwbc::hal::socketcan;

  const auto parse = app::parseMotorEmulatorOptions(std::vector<std::string>(argv + 1, argv + argc));
  if (!parse.ok()) {
    std::fprintf(stderr, "pat-motor-emulator: %s\n%s", parse.error.c_str(), app::kMotorEmulatorUsage);
    return 2;
  }
  const auto& options = parse.options;
  if (options.help) {
    std::fputs(app::kMotorEmulatorUsage, stdout);
    return 0;
  }

  const auto mapping = rmpwbc::hal::motor::patJointMapping();
  socketcan::SocketCanOptions can_options;
  for (const auto& joint : mapping) can_options.accept_ids.push_back(joint.motor_id);  // commands only
  socketcan::SocketCanTransport transport;
  const auto opened = transport.open(options.interface_name, can_options);
  if (!opened.ok()) {
    std::fprintf(stderr, "pat-motor-emulator: %s\n", opened.message.c_str());
    return 1;
  }

  motors::EmulatedMotorSettings settings;
  settings.reply_with_status = options.status_replies;
  settings.control_period = 1.0 / options.physics_rate;
  motors::EmulatedMotorSet<kJoints> set(transport, mapping, settings);
  for (int j = 0; j < kJoints; ++j) {
    const auto id = mapping[static_cast<std::size_t>(j)].motor_id;
    for (const auto silent : options.silent_motors) {
      if (silent == id) set.motor(j).setResponding(false);
    }
    for (const auto& error : options.error_codes) {
      if (error.motor_id == id) set.motor(j).setErrorCode(error.code);
    }
  }
  motors::RigidJointLoad<kJoints> load(motors::RigidJointLoad<kJoints>::JointVector::Constant(options.inertia),
                                       1.0 / options.physics_rate);

  if (options.priority > 0) {
    rmpwbc::hal::rt::RealtimeSettings realtime;
    realtime.fifo_priority = options.priority;
    realtime.require = true;
    const auto report = rmpwbc::hal::rt::configureRealtime(realtime);
    if (!report.acceptable(realtime)) {
      std::fprintf(stderr, "pat-motor-emulator: --priority %d refused:\n%s", options.priority,
                   report.summary().c_str());
      return 1;
    }
  }

  app::ImuPtyStreamer imu;
  if (!options.imu_pty.empty()) {
    const std::string error = imu.open(options.imu_pty, options.imu_rate);
    if (!error.empty()) {
      std::fprintf(stderr, "pat-motor-emulator: %s\n", error.c_str());
      return 1;
    }
  }

  struct sigaction action {};
  action.sa_handler = requestStop;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);

  std::printf("pat-motor-emulator: %d motors on %s, inertia %.3g kg m^2, physics %.0f Hz%s%s%s\n", kJoints,
              options.interface_name.c_str(), options.inertia, options.physics_rate,
              options.status_replies ? ", 8-byte replies" : "", imu.isOpen() ? ", IMU on " : "",
              imu.isOpen() ? options.imu_pty.c_str() : "");
  std::fflush(stdout);

  using Clock = rmpwbc::hal::rt::MonotonicClock;
  const std::int64_t start_ns = Clock::nowNs();
  std::int64_t last_ns = start_ns;
  std::uint64_t bus_errors = 0;
  bool link_was_down = false;
  while (g_stop == 0) {
    const std::int64_t now_ns = Clock::nowNs();
    if (options.duration > 0.0 && static_cast<double>(now_ns - start_ns) * 1e-9 >= options.duration) break;
    // Sleep until a command arrives (or 1 ms, so the joints keep moving without traffic), then bring the joints
    // to the present and answer what arrived from the state at this instant, as the real motors do.
    const CanStatus readable =
        transport.waitReadable(std::chrono::microseconds{imu.isOpen() ? 500 : 1000});
    const std::int64_t woke_ns = Clock::nowNs();
    load.advance(set, static_cast<double>(woke_ns - last_ns) * 1e-9);
    last_ns = woke_ns;
    imu.publish(woke_ns);
    if (readable == CanStatus::kBusError) {
      ++bus_errors;
      if (!link_was_down) std::fprintf(stderr, "pat-motor-emulator: bus error on %s (interface down?)\n",
                                       options.interface_name.c_str());
      link_was_down = true;
      sleepMs(10);  // the motors are cut off from the host; wait for the interface to come back
      continue;
    }
    if (link_was_down && !transport.linkDown()) {
      std::fprintf(stderr, "pat-motor-emulator: %s is back\n", options.interface_name.c_str());
      link_was_down = false;
    }
    if (readable == CanStatus::kOk) set.service();
  }

  const double ran = static_cast<double>(Clock::nowNs() - start_ns) * 1e-9;
  const auto& statistics = transport.statistics();
  std::printf("emulator_seconds: %.3f\n", ran);
  std::printf("frames_received: %llu\n", static_cast<unsigned long long>(statistics.frames_received));
  std::printf("replies_sent: %llu\n", static_cast<unsigned long long>(statistics.frames_sent));
  std::printf("replies_lost: %llu\n", static_cast<unsigned long long>(set.lostReplies()));
  std::printf("unknown_frames: %llu\n", static_cast<unsigned long long>(set.unknownFrames()));
  std::printf("bus_errors: %llu\n", static_cast<unsigned long long>(bus_errors));
  std::printf("link_down_events: %llu\n", static_cast<unsigned long long>(statistics.link_down_events));
  std::printf("error_frames: %llu (%s)\n", static_cast<unsigned long long>(statistics.error_frames),
              socketcan::describeErrorEvents(statistics.error_events));
  std::printf("physics_steps: %lld (skipped %lld)\n", static_cast<long long>(load.steps()),
              static_cast<long long>(load.skipped()));
  if (imu.isOpen()) {
    std::printf("imu_packets: %llu (dropped %llu)\n", static_cast<unsigned long long>(imu.packetsWritten()),
                static_cast<unsigned long long>(imu.packetsDropped()));
  }
  for (int j = 0; j < kJoints; ++j) {
    const auto& motor = set.motor(j);
    std::printf("motor %u %s: frames %llu ignored %llu motor_mode %d q %.4f rad qd %.4f rad/s\n",
                motor.mapping().motor_id, motor.mapping().joint_name,
                static_cast<unsigned long long>(motor.framesTaken()),
                static_cast<unsigned long long>(motor.framesIgnored()), motor.motorMode() ? 1 : 0,
                load.position()[j], load.velocity()[j]);
  }
  return 0;
}
