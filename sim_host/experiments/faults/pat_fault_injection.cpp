#include "sim_host/experiments/faults/pat_fault_injection.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "firmware/control/locomotion_config_file.hpp"
#include "firmware/safety/sensor_monitor.hpp"
#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "sim_host/simulation/mit_bus_actuation.hpp"

namespace rmpwbc::sim {
namespace {

using safety::FaultReason;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sensor-side injections: applied to every frame from the injection time on.
class SensorFault final : public PatSimulation::SensorFaultHook {
 public:
  SensorFault(FaultClass fault, std::int64_t start_ns) : fault_(fault), start_ns_(start_ns) {}
  void apply(PatSimulation::Sensors& f, std::int64_t time_ns) override {
    if (time_ns < start_ns_) return;
    switch (fault_) {
      case FaultClass::kImuSilent: f.imu.valid = false; break;
      case FaultClass::kImuGarbage:  // what a decoder without checks would make of a corrupted packet
        f.imu.orientation.coeffs() << 0.9, -0.7, 0.4, 0.1;
        f.imu.angular_velocity << 1e4, -3e3, 77.0;
        break;
      case FaultClass::kImuFrozen:
        if (!frozen_) {
          held_ = f.imu;
          frozen_ = true;
        }
        f.imu = held_;
        break;
      case FaultClass::kMocapLost: f.mocap.valid = false; break;
      case FaultClass::kNanJointVelocity: f.joint_velocity[1] = kNaN; break;
      case FaultClass::kNanImuRate: f.imu.angular_velocity.x() = kNaN; break;
      case FaultClass::kNanMocap: f.mocap.position.z() = kNaN; break;
      case FaultClass::kEstimatorDivergence:  // an accelerometer bias within the sensor's range
        f.imu.linear_acceleration.x() += 150.0;
        break;
      case FaultClass::kJointPositionLimit: f.joint_position[2] += 3.0; break;  // a slipped knee encoder
      case FaultClass::kJointVelocityLimit: f.joint_velocity[0] = 200.0; break;
      case FaultClass::kJointVelocityImplausible:  // the reply's velocity field stuck at full scale
        f.joint_velocity[0] = 50.0;
        f.joint_fault[0] |= io::kFaultJointVelocitySaturated;
        f.fault_flags |= io::kFaultJointVelocitySaturated;
        break;
      case FaultClass::kTorqueSaturation:  // the left hip reports its effort limit (a jammed joint)
        f.joint_torque[1] = Pat::kDescription.bodies[2].effort_limit;
        break;
      default: break;
    }
  }

 private:
  FaultClass fault_;
  std::int64_t start_ns_;
  bool frozen_ = false;
  io::ImuSample held_{};
};

bool isSensorFault(FaultClass f) {
  return f != FaultClass::kOneMotorSilent && f != FaultClass::kAllMotorsSilent && f != FaultClass::kMotorErrorCode &&
         f != FaultClass::kBusOff && f != FaultClass::kCorruptAndForeignFrames && f != FaultClass::kLateReplies &&
         f != FaultClass::kQpFailing;
}

// Motor- and bus-side injections, on the device side of the in-process CAN bus.
void applyMotorFault(FaultClass fault, MitBusActuation<6>& act) {
  switch (fault) {
    case FaultClass::kOneMotorSilent: act.motors().motor(1).setResponding(false); break;
    case FaultClass::kAllMotorsSilent:
      for (int j = 0; j < 6; ++j) act.motors().motor(j).setResponding(false);
      break;
    case FaultClass::kMotorErrorCode: act.motors().motor(2).setErrorCode(0x03); break;  // e.g. over-temperature
    case FaultClass::kBusOff: act.bus().setBusOff(true); break;
    default: break;
  }
}

// Every tick: a short frame, an 8-byte frame of garbage and a reply from an id no joint has.
void injectBadFrames(MitBusActuation<6>& act) {
  hal::can::CanFrame shorty{};
  shorty.id = hal::motor::patJointMapping()[0].motor_id;
  shorty.dlc = 3;
  hal::can::CanFrame garbage{};
  garbage.id = hal::motor::patJointMapping()[3].motor_id;
  garbage.dlc = 8;
  for (std::uint8_t i = 0; i < 8; ++i) garbage.data[i] = static_cast<std::uint8_t>(0xA5 ^ (i * 37));
  hal::can::CanFrame stranger{};
  stranger.id = 0x7E;
  stranger.dlc = 6;
  for (const auto& f : {shorty, garbage, stranger}) act.bus().device().send(f);
}

// Late replies: on every second tick the left hip's reply is held back until after that tick's read() (as if it
// arrived after the driver stopped waiting, reply_timeout), and put on the wire just before the next tick's reply.
// Runs between ticks, when the motors' replies are queued for the driver.
class LateReplies {
 public:
  void apply(MitBusActuation<6>& act) {
    std::array<hal::can::CanFrame, hal::can::InProcessBus::kQueueCapacity> queued{};
    std::size_t n = 0;
    while (n < queued.size() && act.bus().host().receive(queued[n], std::chrono::microseconds{0}) ==
                                    hal::can::CanStatus::kOk) {
      ++n;
    }
    const bool hold = (tick_++ % 2) == 0;
    if (has_held_) {
      act.bus().device().send(held_);  // last tick's reply first: the driver keeps the newest
      has_held_ = false;
    }
    const std::uint8_t late_id = hal::motor::patJointMapping()[1].motor_id;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t id = 0;
      if (hold && hal::motor::replyMotorId(queued[i], id) == hal::motor::CodecError::kNone && id == late_id) {
        held_ = queued[i];
        has_held_ = true;
        continue;
      }
      act.bus().device().send(queued[i]);
    }
  }

 private:
  std::uint64_t tick_ = 0;
  hal::can::CanFrame held_{};
  bool has_held_ = false;
};

bool safeCommand(const io::CommandFrame<6>& c, safety::SafetyState state) {
  for (const io::JointCommand& j : c.joints) {
    if (j.kp != 0.0 || j.tau_ff != 0.0 || j.q_des != 0.0 || j.qd_des != 0.0) return false;
    if (state == safety::SafetyState::kOff && (j.enable || j.kd != 0.0)) return false;
  }
  return true;
}

}  // namespace

bool FaultRunResult::asDefined() const {
  if (!info.must_stop) return !detected && !fell;
  return detected && reason == info.expected_reason && motors_safe && logged;
}

const std::vector<FaultClassInfo>& faultClasses() {
  static const std::vector<FaultClassInfo> k = {
      {FaultClass::kOneMotorSilent, "one-motor-silent", "left hip motor stops answering", true,
       FaultReason::kSensorFault, "Hil.stale-motor"},
      {FaultClass::kAllMotorsSilent, "all-motors-silent", "all six motors stop answering", true,
       FaultReason::kSensorFault, "Hil.all-motors-silent"},
      {FaultClass::kMotorErrorCode, "motor-error-code",
       "left knee motor sets error code 3; Pat's motors answer with the 6-byte reply, which has no error field, so it "
       "cannot be seen (the 8-byte variant is flagged: MotorBus unit test)",
       false, FaultReason::kNone,
       "Hil.motor-error-code (the 8-byte reply variant with error code 3: the firmware stops, motor 3 reported error "
       "code 3)"},
      {FaultClass::kLateReplies, "late-replies",
       "left hip's reply arrives after the driver stopped waiting on every second tick (the next read finds two and "
       "keeps the newest)",
       false, FaultReason::kNone, "Hil.late-replies"},
      {FaultClass::kBusOff, "bus-off", "CAN bus off (every send and receive fails)", true, FaultReason::kSensorFault,
       "Hil.bus-off (the controller's CAN_ERR_BUSOFF error frame), Hil.bus-off-retry (off for 0.5 s: frames lost, "
       "no replies), Hil.can-closed (the interface gone): the firmware stops, bus error, and retries zero torque and "
       "exit motor mode every 100 ms until every motor has answered (OFF) or the operator's off"},
      {FaultClass::kCorruptAndForeignFrames, "corrupt-frames",
       "every tick a 3-byte frame, an 8-byte garbage frame and a frame from unknown id 0x7E", false,
       FaultReason::kNone, "Hil.bad-frames"},
      {FaultClass::kImuSilent, "imu-silent", "IMU delivers no valid sample", true, FaultReason::kSensorFault, "Hil.stale-imu"},
      {FaultClass::kImuGarbage, "imu-garbage", "IMU values decoded from a corrupt packet (non-unit quaternion, 1e4 rad/s)",
       true, FaultReason::kSensorFault, "Hil.imu-checksum"},
      {FaultClass::kImuFrozen, "imu-frozen", "IMU repeats one identical sample", true, FaultReason::kSensorFault, "Hil.imu-frozen"},
      {FaultClass::kMocapLost, "mocap-lost", "motion capture delivers nothing", false, FaultReason::kNone, "Hil.stale-mocap"},
      {FaultClass::kNanJointVelocity, "nan-joint", "left hip velocity reads NaN", true, FaultReason::kSensorFault,
       "Hil.joint-full-scale (the MIT reply's fixed-point fields cannot carry NaN; the nearest, every field at its "
       "full-scale code, reads +12.5 rad: joint position limit)"},
      {FaultClass::kNanImuRate, "nan-imu", "IMU roll rate reads NaN", true, FaultReason::kSensorFault,
       "Hil.imu-nan (a NaN float in the MIP packet is rejected by the parser: IMU stale)"},
      {FaultClass::kNanMocap, "nan-mocap", "motion-capture height reads NaN", false, FaultReason::kNone, "Hil.mocap-nan"},
      {FaultClass::kEstimatorDivergence, "estimator-divergence",
       "accelerometer x bias of +150 m/s^2: the leg-kinematics update keeps the estimate bounded (below the 3 m/s "
       "divergence limit, which the supervisor unit test trips)",
       false, FaultReason::kNone,
       "Hil.imu-accel-bias (the same bias in the firmware's IMU packets: no stop there either)"},
      {FaultClass::kQpFailing, "qp-failing",
       "every WBIC QP solve fails (its solver set to reject every Hessian as ill-conditioned); each failing tick "
       "keeps the MPC forces",
       true, FaultReason::kControllerFault,
       "not injectable from outside: the failure is provoked through the QP solver's settings, which no firmware "
       "input reaches, and no sensor input is known that makes the QP fail before another check stops the robot"},
      {FaultClass::kJointPositionLimit, "joint-position-limit", "left knee encoder slips by +3 rad", true,
       FaultReason::kJointPositionLimit, "Hil.encoder-slip"},
      {FaultClass::kJointVelocityLimit, "joint-velocity-limit", "left abduction velocity reads 200 rad/s", true,
       FaultReason::kJointVelocityLimit,
       "not injectable from outside: the fastest velocity an MIT reply can encode (AK60-6 50 rad/s, AK80-9 25.64 "
       "rad/s, 16.5 rad/s at the knee) is below every joint's limit (1.5 x URDF: 67.5, 33.75, 21.7 rad/s); a reply "
       "at full scale is flagged (0x200), not a stop by itself (next row)"},
      {FaultClass::kJointVelocityImplausible, "joint-velocity-implausible",
       "left abduction velocity reads its motor's full scale (50 rad/s, flagged saturated) while the joint barely "
       "moves: the position does not follow for 10 ms",
       true, FaultReason::kSensorFault,
       "Hil.joint-velocity-implausible (motor 1's reply with its velocity field at the full-scale code)"},
      {FaultClass::kTorqueSaturation, "torque-saturation", "left hip reports its effort limit continuously", true,
       FaultReason::kTorqueSaturation, "Hil.torque-limit (the reply's torque at its full-scale code, 18 N m)"},
  };
  return k;
}

const FaultClassInfo& faultClassByName(const std::string& name) {
  for (const FaultClassInfo& i : faultClasses()) {
    if (name == i.name) return i;
  }
  throw std::invalid_argument("unknown fault class '" + name + "'");
}

double leftSwingInjectionTime(const control::LocomotionConfig& config) {
  const gait::GaitParameters& g = config.gait;
  const double cycle_start = kFaultRunStepCommandTime + g.weight_shift_duration;
  // Each foot's swing follows dual support and unload; the first swing foot's in the first half of the cycle.
  const double left_half = g.first_swing_foot == gait::Foot::kLeft ? 0.0 : 0.5 * g.period;
  const double second_left_swing = cycle_start + g.period + left_half + g.dual_support_duration + g.unload_duration;
  return second_left_swing + 0.25 * g.swingDuration();
}

FaultRunResult runFaultScenario(FaultClass fault, const FaultRunOptions& options) {
  FaultRunResult r;
  for (const FaultClassInfo& i : faultClasses()) {
    if (i.fault == fault) r.info = i;
  }
  const control::LocomotionConfig config = control::loadLocomotionConfig(RMPWBC_DEFAULT_CONFIG);
  auto controller = std::make_unique<PatController>();
  if (const char* error = controller->setConfig(config)) throw std::runtime_error(error);
  auto sim = makePatSimulation(standingConfiguration({}), options.seed);
  auto* act = dynamic_cast<MitBusActuation<6>*>(&sim->actuation());
  if (act == nullptr) throw std::logic_error("fault injection needs the MIT-CAN actuation path");
  const double dt = sim->settings().control_period;
  FaultRunOptions o = options;
  // On a tick: the detection delays then count from the first tick that sees the fault.
  if (o.inject_at <= 0.0) o.inject_at = dt * std::ceil(leftSwingInjectionTime(config) / dt - 1e-9);
  r.inject_at = o.inject_at;
  const auto inject_ns = static_cast<std::int64_t>(std::llround(o.inject_at * 1e9));
  SensorFault sensor_fault(fault, inject_ns);
  if (isSensorFault(fault)) sim->setSensorFaultHook(&sensor_fault);
  const auto ticks = static_cast<std::int64_t>(std::llround((o.inject_at + o.observe_for) / dt));
  bool commanded = false, injected = false;
  LateReplies late_replies;
  // The controller checks a copy of each frame (its SensorMonitor); the same monitor here reports the bits it saw.
  safety::SensorMonitor<6> monitor;
  safety::SafetyState logged_state = safety::SafetyState::kRunning;
  sim->run(*controller, ticks, [&](const PatSimulation& s, const control::TickRecord&) {
    if (!commanded && s.time() >= kFaultRunStepCommandTime) {
      controller->command({gait::CommandType::kStepInPlace, Eigen::Vector2d::Zero()});
      commanded = true;
    }
    // The simulator's clock after this tick is the next tick's time: inject so the next tick sees the fault.
    if (!injected && s.time() >= o.inject_at - 1e-9) {
      applyMotorFault(fault, *act);
      if (fault == FaultClass::kQpFailing) {
        qp::QpSettings qp_settings = controller->wbcQpSettings();
        qp_settings.min_pivot_ratio = 1.0;  // min(diag L)^2 <= max(diag L)^2 always: "not convex", every solve
        controller->setWbcQpSettings(qp_settings);
      }
      injected = true;
    }
    if (injected && fault == FaultClass::kCorruptAndForeignFrames) injectBadFrames(*act);
    if (injected && fault == FaultClass::kLateReplies) late_replies.apply(*act);
    io::SensorFrame<6> checked = s.lastSensors();
    monitor.check(checked);
    r.sensor_flags |= checked.fault_flags;
    const auto& st = controller->status();
    logged_state = st.safety;  // what the run's log (CSV column safety_state) records this tick
    if (!r.detected && st.safety != safety::SafetyState::kRunning) {
      r.detected = true;
      r.reason = st.fault;
      r.detection_delay = st.time - o.inject_at;
      r.logged = logged_state != safety::SafetyState::kRunning && st.fault != FaultReason::kNone;
    }
    return true;
  });
  const auto& st = controller->status();
  r.final_state = st.safety;
  r.fell = sim->fall().fallen();
  r.fall_time = sim->fall().fallTime();
  r.motors_safe = r.detected && safeCommand(sim->lastCommands(), st.safety);
  r.simulated_time = sim->time();
  return r;
}

std::string formatFaultTable(const std::vector<FaultRunResult>& results, const FaultRunOptions& o) {
  std::string out;
  char line[2048];
  const double inject_at = results.empty() ? o.inject_at : results.front().inject_at;
  std::snprintf(line, sizeof line,
                "Fault injected at %.3f s of stepping in place (%s; seed %llu), observed for %.1f s after it.\n\n",
                inject_at, o.inject_at <= 0.0 ? "a quarter into the second left swing of the gait schedule" : "--inject-at",
                static_cast<unsigned long long>(o.seed), o.observe_for);
  out += line;
  out += "| fault | injection | detected after | reaction (supervisor reason) | end state | fell | motors safe | "
         "in log | as defined | also through the firmware |\n";
  out += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const FaultRunResult& r : results) {
    char detected[64];
    if (r.detected) {
      std::snprintf(detected, sizeof detected, "%.0f ms", 1e3 * r.detection_delay);
    } else {
      std::snprintf(detected, sizeof detected, "not a stop");
    }
    char fell[48];
    if (r.fell) {
      std::snprintf(fell, sizeof fell, "yes, %.2f s after", r.fall_time - r.inject_at);
    } else {
      std::snprintf(fell, sizeof fell, "no");
    }
    const std::string reaction = r.detected ? std::string("stop: ") + safety::toString(r.reason)
                                            : std::string("keeps stepping (degraded, flag 0x") +
                                                  [&] {
                                                    char hex[16];
                                                    std::snprintf(hex, sizeof hex, "%x", r.sensor_flags);
                                                    return std::string(hex);
                                                  }() + ")";
    std::snprintf(line, sizeof line, "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", r.info.name,
                  r.info.injection, detected, reaction.c_str(), safety::toString(r.final_state), fell,
                  r.detected ? (r.motors_safe ? "yes" : "NO") : "n/a (running)",
                  r.detected ? (r.logged ? "yes" : "NO") : "flags only", r.asDefined() ? "yes" : "NO",
                  r.info.firmware_test != nullptr ? r.info.firmware_test : "-");
    out += line;
  }
  return out;
}

}  // namespace rmpwbc::sim
