// The lockstep simulation: the controller, through the firmware's loop runner, against the ODE world.
//
// One control tick of period T (2 ms for Pat) at time t_k:
//   1. runner.tick(t_k): hardware.read(sensors)   joints from the actuation (MotorBus replies or encoders),
//                                                  IMU and mocap samples taken at t_k (emulators, latency)
//                        controller.update(...)
//                        hardware.write(commands)  to the actuation (MotorBus -> CAN frames)
//   2. actuation.beginInterval()                   (the emulated motors take their frames)
//   3. T / h physics steps of h (0.5 ms): joint torques from the actuation given the joint state at the start
//      of the step, pushes, dWorldStep; the self-collision detector checks every step
//   4. actuation.endInterval(q, qd)                (the motors reply with the state at t_k + T)
//   5. sensors sampled at t_{k+1}, fall detector, the per-tick callback.
// Everything is a function of (initial state, settings, seed, controller): runs are bit-reproducible, and
// independent Simulation objects can run in parallel threads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include "firmware/control/loop_runner.hpp"
#include "firmware/io/command_frame.hpp"
#include "firmware/io/sensor_frame.hpp"
#include "hal/imu/mip_imu_parser.hpp"
#include "sim_host/detectors/fall_detector.hpp"
#include "sim_host/detectors/self_collision_detector.hpp"
#include "sim_host/sensors/gaussian_noise.hpp"
#include "sim_host/sensors/imu_emulator.hpp"
#include "sim_host/sensors/mocap_emulator.hpp"
#include "sim_host/simulation/joint_actuation.hpp"
#include "sim_host/world/sim_world.hpp"

namespace rmpwbc::sim {

struct SimulationSettings {
  WorldSettings world;            // world.time_step is the physics step
  double control_period = 0.002;  // s; an integer multiple of the physics step
  ImuSettings imu;
  MocapSettings mocap;
  FallDetectorSettings fall;
  std::uint64_t seed = 1;         // the run's seed; each noise stream derives its own (deriveSeed)
  bool self_collision_every_step = true;  // else once per control tick
  // The controller's IMU sample passes through the robot's MIP encoding and parser (single-precision floats, as
  // the device sends them), so the in-process run sees exactly what pat-firmware sees in hardware-in-the-loop.
  bool imu_through_mip = true;
};

// Seed streams of one run.
enum SeedStream : std::uint64_t { kSeedImu = 1, kSeedMocap = 2, kSeedEncoders = 3 };

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
class Simulation {
 public:
  using World = SimWorld<kBodies, kFrames, kCapsules, kFeet>;
  static constexpr int kJoints = World::kNumJoints;
  using Description = typename World::Description;
  using ConfigVector = typename World::ConfigVector;
  using TangentVector = typename World::TangentVector;
  using JointVector = typename World::JointVector;
  using Sensors = io::SensorFrame<kJoints>;
  using Commands = io::CommandFrame<kJoints>;

  // Fault injection: called on every sensor frame after the simulator filled it and before the controller sees it
  // (a broken sensor, cable or driver). Not owned; nullptr (the default) leaves the frames alone.
  class SensorFaultHook {
   public:
    virtual ~SensorFaultHook() = default;
    virtual void apply(Sensors& frame, std::int64_t time_ns) = 0;
  };
  void setSensorFaultHook(SensorFaultHook* hook) { sensor_fault_hook_ = hook; }

  // What the loop runner talks to.
  class Hardware {
   public:
    explicit Hardware(Simulation& sim) : sim_(sim) {}
    ActuationStatus read(Sensors& frame) { return sim_.readSensors(frame); }
    ActuationStatus write(const Commands& commands) { return sim_.actuation_->write(commands); }

   private:
    Simulation& sim_;
  };

  Simulation(const Description& description, const SimulationSettings& settings,
             std::unique_ptr<JointActuation<kJoints>> actuation)
      : settings_(settings),
        actuation_(std::move(actuation)),
        world_(description, worldSettings(settings, *actuation_)),
        imu_(settings.imu, deriveSeed(settings.seed, kSeedImu)),
        mocap_(settings.mocap, deriveSeed(settings.seed, kSeedMocap)),
        collisions_(std::span<const model::BodyDescription>(description.bodies.data(), description.bodies.size()),
                    std::span<const model::CapsuleDescription>(description.capsules.data(),
                                                               description.capsules.size())),
        fall_(settings.fall),
        hardware_(*this) {
    const double ratio = settings.control_period / settings.world.time_step;
    substeps_ = static_cast<int>(std::lround(ratio));
    if (substeps_ < 1 || std::abs(ratio - substeps_) > 1e-9) {
      throw std::invalid_argument("control_period must be an integer multiple of the physics time step");
    }
    control_period_ns_ = std::llround(settings.control_period * 1e9);
  }

  // Puts the robot in (q, v) at time 0 and restarts every emulator and detector from the seed.
  void reset(const ConfigVector& q, const TangentVector& v) {
    world_.setState(q, v);
    world_.core().setTime(0);
    world_.setJointTorques(JointVector::Zero());
    tick_ = 0;
    base_held_ = false;
    q_ = q;
    v_ = v;
    q_.template segment<4>(3).normalize();
    actuation_->reset(q_.template tail<kJoints>(), v_.template tail<kJoints>());
    last_tau_.setZero();
    collisions_.reset();
    fall_.reset();
    const Eigen::Matrix3d r = baseRotation();
    base_velocity_world_ = r * v_.template head<3>();
    imu_.reset(imuTruth(Eigen::Vector3d::Zero()), 0);
    mocap_.reset(q_.template head<3>(), base_velocity_world_, 0);
    sampleSensors(Eigen::Vector3d::Zero());
    updateDetectors();
  }

  // Runs `ticks` control ticks with `controller` through the firmware's loop runner. After each tick
  // `on_tick(const Simulation&, const control::TickRecord&)` is called (logging); return false from it to stop.
  template <typename Controller, typename OnTick>
  std::int64_t run(Controller& controller, std::int64_t ticks, OnTick&& on_tick) {
    control::LoopRunner<kJoints, Hardware, Controller> runner(hardware_, controller);
    std::int64_t done = 0;
    for (; done < ticks; ++done) {
      const control::TickRecord& record = runner.tick(tick_ * control_period_ns_);
      last_commands_ = runner.commands();
      last_sensors_ = runner.sensors();
      advance();
      if (!on_tick(static_cast<const Simulation&>(*this), record)) {
        ++done;
        break;
      }
    }
    return done;
  }
  template <typename Controller>
  std::int64_t run(Controller& controller, std::int64_t ticks) {
    return run(controller, ticks, [](const Simulation&, const control::TickRecord&) { return true; });
  }

  // Physics of one control interval with the commands already written (used by run(); public for tests that
  // drive the actuation directly).
  void advance() {
    const Eigen::Vector3d v_world_start = base_velocity_world_;
    actuation_->beginInterval();
    JointVector tau;
    for (int s = 0; s < substeps_; ++s) {
      actuation_->jointTorques(q_.template tail<kJoints>(), v_.template tail<kJoints>(), settings_.world.time_step,
                               tau);
      world_.setJointTorques(tau);
      world_.step();
      world_.getState(q_, v_);
      if (base_held_) {
        q_.template head<7>() = held_base_;
        v_.template head<6>().setZero();
        world_.setState(q_, v_);
      }
      if (settings_.self_collision_every_step || s + 1 == substeps_) checkSelfCollision();
    }
    last_tau_ = tau;
    actuation_->endInterval(q_.template tail<kJoints>(), v_.template tail<kJoints>());
    ++tick_;
    base_velocity_world_ = baseRotation() * v_.template head<3>();
    sampleSensors((base_velocity_world_ - v_world_start) / settings_.control_period);
    updateDetectors();
  }

  // State and results.
  [[nodiscard]] double time() const { return static_cast<double>(tick_) * settings_.control_period; }
  [[nodiscard]] std::int64_t tick() const { return tick_; }
  [[nodiscard]] const ConfigVector& q() const { return q_; }
  [[nodiscard]] const TangentVector& v() const { return v_; }
  [[nodiscard]] const JointVector& appliedTorques() const { return last_tau_; }  // last physics step's
  [[nodiscard]] const Commands& lastCommands() const { return last_commands_; }
  [[nodiscard]] const Sensors& lastSensors() const { return last_sensors_; }
  // This tick's IMU and mocap samples as the emulators produced them (before any encoding): what the
  // hardware-in-the-loop server sends to the robot program.
  [[nodiscard]] const io::ImuSample& imuSample() const { return imu_sample_; }
  [[nodiscard]] const io::MocapSample& mocapSample() const { return mocap_sample_; }
  // Hardware-in-the-loop HOLD: the base kept at its pose (as held by a person or a stand) while the joints move.
  void holdBase(bool held) { base_held_ = held; held_base_ = q_.template head<7>(); }
  [[nodiscard]] Eigen::Vector3d footForce(int foot) const { return world_.core().footForce(foot); }
  [[nodiscard]] const SelfCollisionDetector& selfCollisions() const { return collisions_; }
  [[nodiscard]] const FallDetector& fall() const { return fall_; }
  [[nodiscard]] World& world() { return world_; }
  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] JointActuation<kJoints>& actuation() { return *actuation_; }
  [[nodiscard]] const SimulationSettings& settings() const { return settings_; }
  [[nodiscard]] int substeps() const { return substeps_; }
  bool addBasePush(const BasePush& push) { return world_.addBasePush(push); }
  Hardware& hardware() { return hardware_; }

 private:
  static WorldSettings worldSettings(const SimulationSettings& s, const JointActuation<kJoints>& actuation) {
    WorldSettings w = s.world;
    w.joint_friction = w.joint_friction && !actuation.appliesJointFriction();
    return w;
  }

  [[nodiscard]] Eigen::Matrix3d baseRotation() const {
    return Eigen::Quaterniond(q_[6], q_[3], q_[4], q_[5]).normalized().toRotationMatrix();
  }

  [[nodiscard]] ImuTruth imuTruth(const Eigen::Vector3d& acceleration_world) const {
    ImuTruth t;
    t.orientation = Eigen::Quaterniond(q_[6], q_[3], q_[4], q_[5]).normalized();
    t.angular_velocity = v_.template segment<3>(3);
    t.specific_force = specificForce(baseRotation(), acceleration_world, settings_.world.gravity);
    return t;
  }

  void sampleSensors(const Eigen::Vector3d& acceleration_world) {
    const std::int64_t t_ns = tick_ * control_period_ns_;
    imu_sample_ = imu_.sample(imuTruth(acceleration_world), t_ns);
    mocap_sample_ = mocap_.sample(q_.template head<3>(), base_velocity_world_, t_ns);
  }

  ActuationStatus readSensors(Sensors& frame) {
    const ActuationStatus status =
        actuation_->read(frame, q_.template tail<kJoints>(), v_.template tail<kJoints>());
    frame.imu = settings_.imu_through_mip ? throughMip(imu_sample_) : imu_sample_;
    frame.mocap = mocap_sample_;
    if (sensor_fault_hook_ != nullptr) sensor_fault_hook_->apply(frame, tick_ * control_period_ns_);
    return status;
  }

  static io::ImuSample throughMip(const io::ImuSample& sample) {
    std::array<std::uint8_t, hal::imu::kMipMaxPacketSize> bytes{};
    const hal::imu::MipImuSettings mip{};
    const std::size_t n = hal::imu::encodeImuSample(sample, mip, bytes.data(), bytes.size());
    io::ImuSample parsed;
    if (n == 0 || hal::imu::parseMipImuPacket(bytes.data(), n, mip, sample.timestamp_ns, parsed) !=
                      hal::imu::ImuParseError::kNone) {
      return io::ImuSample{};  // not valid: what the robot's parser would have made of it
    }
    return parsed;
  }

  void checkSelfCollision() {
    for (int b = 0; b < World::kNumBodies; ++b) {
      world_.core().bodyPose(b, origins_[static_cast<std::size_t>(b)], rotations_[static_cast<std::size_t>(b)]);
    }
    collisions_.update(world_.time(), origins_, rotations_);
  }

  void updateDetectors() { fall_.update(time(), q_[2]); }

  SimulationSettings settings_;
  std::unique_ptr<JointActuation<kJoints>> actuation_;
  World world_;
  ImuEmulator imu_;
  MocapEmulator mocap_;
  SelfCollisionDetector collisions_;
  FallDetector fall_;
  Hardware hardware_;
  SensorFaultHook* sensor_fault_hook_ = nullptr;
  int substeps_ = 1;
  std::int64_t control_period_ns_ = 0;
  std::int64_t tick_ = 0;
  ConfigVector q_ = ConfigVector::Zero();
  TangentVector v_ = TangentVector::Zero();
  JointVector last_tau_ = JointVector::Zero();
  Eigen::Vector3d base_velocity_world_ = Eigen::Vector3d::Zero();
  io::ImuSample imu_sample_;
  io::MocapSample mocap_sample_;
  bool base_held_ = false;
  Eigen::Matrix<double, 7, 1> held_base_ = Eigen::Matrix<double, 7, 1>::Zero();
  Commands last_commands_{};
  Sensors last_sensors_{};
  std::array<Eigen::Vector3d, kBodies> origins_{};
  std::array<Eigen::Matrix3d, kBodies> rotations_{};
};

template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
std::array<double, kBodies - 1> jointEffortLimits(const model::RobotDescription<kBodies, kFrames, kCapsules, kFeet>& d) {
  std::array<double, kBodies - 1> out{};
  for (std::size_t j = 0; j + 1 < kBodies; ++j) out[j] = d.bodies[j + 1].effort_limit;
  return out;
}
template <std::size_t kBodies, std::size_t kFrames, std::size_t kCapsules, std::size_t kFeet>
std::array<double, kBodies - 1> jointGearRatios(const model::RobotDescription<kBodies, kFrames, kCapsules, kFeet>& d) {
  std::array<double, kBodies - 1> out{};
  for (std::size_t j = 0; j + 1 < kBodies; ++j) out[j] = d.bodies[j + 1].gear_ratio;
  return out;
}

}  // namespace rmpwbc::sim
