#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <span>
#include <stdexcept>

#include "sim_host/detectors/segment_distance.hpp"
#include "sim_host/detectors/self_collision_detector.hpp"
#include "sim_host/sensors/gaussian_noise.hpp"
#include "sim_host/world/sim_world.hpp"

namespace rmpwbc::sim::mc {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<double, kNumFeet> kSx{1.0, 1.0, -1.0, -1.0};   // FR FL HR HL
constexpr std::array<double, kNumFeet> kSy{-1.0, 1.0, -1.0, 1.0};

// Mini Cheetah actuator (data sheet): torque constant 0.05 N m/A on the rotor, winding 0.173 ohm, peak 3 N m on
// the rotor, 24 V supply. Joint torque = gear * motor torque.
constexpr double kTorqueConstant = 0.05;
constexpr double kResistance = 0.173;
constexpr double kSupply = 24.0;
constexpr double kPeakRotorTorque = 3.0;

// The torque the motor can deliver at joint rate qd for a commanded joint torque (DC-machine envelope: the
// current within the peak and within what the supply can drive against the back-EMF).
double motorTorque(double tau, double qd, double gear) {
  const double w = gear * qd;
  const double i_peak = kPeakRotorTorque / kTorqueConstant;
  const double i_max = std::min(i_peak, (kSupply - kTorqueConstant * w) / kResistance);
  const double i_min = std::max(-i_peak, (-kSupply - kTorqueConstant * w) / kResistance);
  const double i_cmd = tau / (kTorqueConstant * gear);
  const double i = i_min <= i_max ? std::clamp(i_cmd, i_min, i_max) : (i_cmd > 0.0 ? i_max : i_min);
  return std::isfinite(i) ? i * kTorqueConstant * gear : 0.0;
}

Eigen::Vector3d toVector(const model::Vec3& v) { return {v[0], v[1], v[2]}; }

// Joint angles whose feet are at the desired positions (damped Gauss-Newton per leg on the generated model).
void solveFeet(const std::array<Eigen::Vector3d, kNumFeet>& feet_world, Robot::ConfigVector& q) {
  Robot::Data d;
  const Robot::TangentVector v = Robot::TangentVector::Zero();
  for (int it = 0; it < 100; ++it) {
    Robot::updateKinematics(d, q, v);
    Robot::computeFootKinematics(d);
    double worst = 0.0;
    for (int f = 0; f < kNumFeet; ++f) {
      const auto uf = static_cast<std::size_t>(f);
      const Eigen::Vector3d e = feet_world[uf] - d.foot_position[uf];
      worst = std::max(worst, e.norm());
      const Eigen::Matrix3d J = d.foot_jacobian[uf].block<3, 3>(0, 6 + 3 * f);
      const Eigen::Matrix3d JJt = J * J.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
      q.segment<3>(7 + 3 * f) += J.transpose() * JJt.ldlt().solve(e);
    }
    if (worst < 1e-10) return;
  }
  throw std::runtime_error("mc: the manoeuvre's start is out of the legs' reach");
}

}  // namespace

std::vector<std::pair<int, int>> collisionPairs() {
  std::vector<std::pair<int, int>> pairs;
  const auto& desc = Robot::kDescription;
  for (int a = 0; a < Robot::kNumCapsules; ++a) {
    for (int b = a + 1; b < Robot::kNumCapsules; ++b) {
      const int ba = desc.capsules[static_cast<std::size_t>(a)].body;
      const int bb = desc.capsules[static_cast<std::size_t>(b)].body;
      const bool adjacent = ba == bb || desc.bodies[static_cast<std::size_t>(ba)].parent == bb ||
                            desc.bodies[static_cast<std::size_t>(bb)].parent == ba;
      if (!adjacent) pairs.emplace_back(a, b);
    }
  }
  if (pairs.size() > static_cast<std::size_t>(kMaxPairs)) throw std::logic_error("mc: more pairs than kMaxPairs");
  return pairs;
}

void manoeuvreFeet(const Manoeuvre& m, double t, std::array<wbc::PointReference, kNumFeet>& feet) {
  const double w = 2.0 * kPi / m.period;
  const double phase = w * t + m.start_phase;
  const double s = std::sin(phase);
  const double c = std::cos(phase);
  for (std::size_t f = 0; f < static_cast<std::size_t>(kNumFeet); ++f) {
    const double sx = kSx[f];
    const double sy = kSy[f];
    feet[f].position = {sx * (m.cx - m.ax * s), sy * (m.cy - m.ay * c), -m.height};
    feet[f].velocity = {-sx * m.ax * w * c, sy * m.ay * w * s, 0.0};
    feet[f].acceleration = {sx * m.ax * w * w * s, sy * m.ay * w * w * c, 0.0};
  }
}

Eigen::Matrix3d weldedRotation() { return Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

void setAlpha(TrialSettings& s, double alpha) {
  s.alpha = alpha;
  s.params = paramsFromAlpha(alpha, s.params);
}

Manoeuvre seededManoeuvre(const Manoeuvre& m, const SeedVariation& variation, std::uint64_t seed) {
  Manoeuvre out = m;
  if (variation.phase == 0.0 && variation.amplitude == 0.0) return out;
  // Its own stream (12), so that the original sweep's stream of joint perturbations (11) is unchanged.
  std::mt19937_64 rng(deriveSeed(seed, 12));
  const auto uniform = [&rng] { return 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0; };  // [-1, 1)
  out.start_phase += variation.phase * uniform();
  const double scale = 1.0 + variation.amplitude * uniform();
  out.ax *= scale;
  out.ay *= scale;
  return out;
}

void manoeuvreState(const Manoeuvre& m, double t, Robot::ConfigVector& q, Robot::TangentVector& v) {
  const auto& desc = Robot::kDescription;
  const Eigen::Matrix3d Rw = weldedRotation();
  std::array<wbc::PointReference, kNumFeet> feet_body{};
  manoeuvreFeet(m, t, feet_body);
  std::array<Eigen::Vector3d, kNumFeet> feet_world{};
  for (std::size_t f = 0; f < feet_world.size(); ++f) feet_world[f] = Rw * feet_body[f].position;
  q = Robot::ConfigVector::Zero();
  q.segment<4>(3) = Eigen::Quaterniond(Rw).coeffs();
  for (int f = 0; f < kNumFeet; ++f) {
    const bool front = kSx[static_cast<std::size_t>(f)] > 0.0;
    q.segment<3>(7 + 3 * f) << 0.0, front ? 0.4 : -1.0, 1.2;  // knees bent, feet towards the middle
  }
  solveFeet(feet_world, q);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& b = desc.bodies[static_cast<std::size_t>(j + 1)];
    if (q[7 + j] < b.position_lower || q[7 + j] > b.position_upper)
      throw std::runtime_error(std::string("mc: the manoeuvre violates the limits of ") + b.joint_name);
  }
  v = Robot::TangentVector::Zero();
  Robot::Data d;
  Robot::updateKinematics(d, q, v);
  Robot::computeFootKinematics(d);
  for (int f = 0; f < kNumFeet; ++f) {
    const auto uf = static_cast<std::size_t>(f);
    const Eigen::Matrix3d J = d.foot_jacobian[uf].block<3, 3>(0, 6 + 3 * f);
    v.segment<3>(6 + 3 * f) = J.partialPivLu().solve(Rw * feet_body[uf].velocity);
  }
}

namespace {

void validateTrial(const TrialSettings& s) {
  if (!(s.duration > 0.0) || !(s.control_period > 0.0) || !(s.physics_step > 0.0) || !std::isfinite(s.duration) ||
      s.duration > 3600.0)
    throw std::invalid_argument("mc: duration, control period and physics step must be positive (duration <= 1 h)");
  const double ratio = s.control_period / s.physics_step;
  const int substeps = static_cast<int>(std::lround(ratio));
  if (substeps < 1 || std::abs(ratio - substeps) > 1e-9)
    throw std::invalid_argument("mc: the control period must be an integer multiple of the physics step");
  if (!(std::isnan(s.alpha) || (s.alpha >= 0.0 && std::isfinite(s.alpha))))
    throw std::invalid_argument("mc: alpha must be >= 0 (or NaN for tuned settings)");
  if (!(s.manoeuvre.period > 0.0) || !(s.manoeuvre.height > 0.0) || !std::isfinite(s.manoeuvre.period))
    throw std::invalid_argument("mc: the manoeuvre's period and height must be positive");
  const SeedVariation& v = s.variation;
  for (double x : {v.joint_angle, v.joint_rate, v.sensor_angle_noise, v.sensor_rate_noise, v.phase, v.amplitude})
    if (!(x >= 0.0) || !std::isfinite(x)) throw std::invalid_argument("mc: seed variations must be finite and >= 0");
  if (v.joint_angle > 0.2 || v.joint_rate > 10.0 || v.sensor_angle_noise > 0.05 || v.sensor_rate_noise > 5.0 ||
      v.phase > 0.5 || v.amplitude > 0.5)
    throw std::invalid_argument(
        "mc: seed variations beyond their ranges (joint angle 0.2 rad, rate 10 rad/s, sensor noise 0.05 rad and "
        "5 rad/s, phase 0.5 rad, amplitude 0.5)");
  validateMethodParams(s.params);
}

}  // namespace

TrialResult runTrial(const TrialSettings& s) {
  validateTrial(s);
  const int substeps = static_cast<int>(std::lround(s.control_period / s.physics_step));
  const auto wall_start = std::chrono::steady_clock::now();
  const auto& desc = Robot::kDescription;
  const Eigen::Matrix3d Rw = weldedRotation();
  const std::vector<std::pair<int, int>> pairs = collisionPairs();
  const int np = static_cast<int>(pairs.size());
  const Manoeuvre manoeuvre = seededManoeuvre(s.manoeuvre, s.variation, s.seed);
  // Start on the manoeuvre (feet on their targets, moving with them), then the seeded perturbation.
  Robot::ConfigVector q;
  Robot::TangentVector v;
  manoeuvreState(manoeuvre, 0.0, q, v);
  std::mt19937_64 rng(deriveSeed(s.seed, 11));
  for (int j = 0; j < kNumJoints; ++j) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1), platform-independent
    q[7 + j] += s.variation.joint_angle * (2.0 * u - 1.0);
  }
  if (s.variation.joint_rate > 0.0) {
    std::mt19937_64 rate_rng(deriveSeed(s.seed, 13));
    for (int j = 0; j < kNumJoints; ++j) {
      const double u = static_cast<double>(rate_rng() >> 11) * 0x1.0p-53;
      v[6 + j] += s.variation.joint_rate * (2.0 * u - 1.0);
    }
  }
  const bool sensor_noise = s.variation.sensor_angle_noise > 0.0 || s.variation.sensor_rate_noise > 0.0;
  GaussianNoise noise(deriveSeed(s.seed, 14));
  std::array<wbc::PointReference, kNumFeet> feet_body{};
  WorldSettings ws;
  ws.time_step = s.physics_step;
  ws.ground = false;
  ws.fixed_base = true;
  auto world = makeWorld(desc, ws);
  world.setState(q, v);
  Controller controller(controllerConfig(s.method, s.params));
  Controller::Command cmd;
  cmd.body_orientation.rotation = Rw;
  cmd.body_position.position.setZero();
  cmd.num_pairs = np;
  for (int i = 0; i < np; ++i) cmd.pairs[static_cast<std::size_t>(i)] = {pairs[static_cast<std::size_t>(i)].first,
                                                                          pairs[static_cast<std::size_t>(i)].second};
  Controller::Output out;
  SelfCollisionDetector detector(std::span<const model::BodyDescription>(desc.bodies.data(), desc.bodies.size()),
                                 std::span<const model::CapsuleDescription>(desc.capsules.data(), desc.capsules.size()),
                                 std::span<const std::pair<int, int>>(pairs.data(), pairs.size()));
  CollisionMetrics metrics(np, s.physics_step);
  std::array<Eigen::Vector3d, Robot::kNumBodies> origins{};
  std::array<Eigen::Matrix3d, Robot::kNumBodies> rotations{};
  std::vector<double> clearance(pairs.size(), 0.0);
  std::vector<int> began;
  std::array<double, kNumJoints> gear{};
  for (int j = 0; j < kNumJoints; ++j) gear[static_cast<std::size_t>(j)] = desc.bodies[static_cast<std::size_t>(j + 1)].gear_ratio;
  TrialResult r;
  r.method = s.method;
  r.alpha = s.alpha;
  r.params = s.params;
  r.seed = s.seed;
  r.period = manoeuvre.period;
  const auto ticks = static_cast<std::int64_t>(std::llround(s.duration / s.control_period));
  r.duration = static_cast<double>(ticks) * s.control_period;
  double tick_seconds = 0.0;
  double rows_sum = 0.0, active_sum = 0.0, iterations_sum = 0.0;
  Robot::Data d;
  Robot::Data d_true;  // the true state's kinematics when the controller reads a noisy one
  Robot::ConfigVector qs;
  Robot::TangentVector vs;
  Robot::JointVector tau;
  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * s.control_period;
    world.getState(qs, vs);
    if (s.record_states) {
      r.record.q.push_back(qs);
      r.record.v.push_back(vs);
    }
    const Robot::Data* truth = &d;
    if (sensor_noise) {
      Robot::updateKinematics(d_true, qs, vs);
      Robot::computeFootKinematics(d_true);
      truth = &d_true;
      for (int j = 0; j < kNumJoints; ++j) {
        qs[7 + j] += s.variation.sensor_angle_noise * noise.next();
        vs[6 + j] += s.variation.sensor_rate_noise * noise.next();
      }
    }
    Controller::Wbc::computeModel(d, qs, vs);
    manoeuvreFeet(manoeuvre, t, feet_body);
    std::array<Eigen::Vector3d, kNumFeet> actual_body{};
    std::array<double, kNumFeet> errors{};
    for (std::size_t f = 0; f < static_cast<std::size_t>(kNumFeet); ++f) {
      cmd.foot[f].position = Rw * feet_body[f].position;
      cmd.foot[f].velocity = Rw * feet_body[f].velocity;
      cmd.foot[f].acceleration = Rw * feet_body[f].acceleration;
      actual_body[f] = Rw.transpose() * truth->foot_position[f];
      errors[f] = (feet_body[f].position - actual_body[f]).norm();
    }
    const auto t0 = std::chrono::steady_clock::now();
    controller.update(d, cmd, out);
    const double dt_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tick_seconds += dt_wall;
    using Result = Controller::Result;
    if (out.status.result != Result::kOk && out.status.result != Result::kCbfInfeasible &&
        out.status.result != Result::kCbfFailed)
      ++r.controller_error_ticks;
    if (out.status.torque_projected) ++r.torque_projected_ticks;
    if (s.method == CollisionMethod::kCbf) {
      rows_sum += out.status.cbf_rows;
      active_sum += out.status.active_pairs;
      iterations_sum += out.status.qp_iterations;
      r.max_cbf_rows = std::max(r.max_cbf_rows, out.status.cbf_rows);
      r.max_cbf_active = std::max(r.max_cbf_active, out.status.active_pairs);
      r.max_qp_iterations = std::max(r.max_qp_iterations, out.status.qp_iterations);
    }
    if (s.record) {
      r.record.time.push_back(t);
      std::array<Eigen::Vector3d, kNumFeet> desired{};
      for (std::size_t f = 0; f < desired.size(); ++f) desired[f] = feet_body[f].position;
      r.record.desired.push_back(desired);
      r.record.actual.push_back(actual_body);
      r.record.tick_seconds.push_back(dt_wall);
    }
    double tick_min_clearance = std::numeric_limits<double>::infinity();
    bool motor_limited = false;
    for (int sub = 0; sub < substeps; ++sub) {
      world.getState(qs, vs);
      for (int j = 0; j < kNumJoints; ++j) {
        tau[j] = motorTorque(out.tau[j], vs[6 + j], gear[static_cast<std::size_t>(j)]);
        // Not an equality test: the envelope's current round trip changes the last bits of an uncut torque.
        if (std::abs(tau[j] - out.tau[j]) > 1e-9 * (1.0 + std::abs(out.tau[j]))) motor_limited = true;
      }
      world.setJointTorques(tau);
      world.step();
      for (int b = 0; b < Robot::kNumBodies; ++b)
        world.core().bodyPose(b, origins[static_cast<std::size_t>(b)], rotations[static_cast<std::size_t>(b)]);
      detector.update(world.time(), origins, rotations);
      for (int p = 0; p < np; ++p) {
        clearance[static_cast<std::size_t>(p)] = detector.clearance(p);
        if (sub == 0) tick_min_clearance = std::min(tick_min_clearance, clearance[static_cast<std::size_t>(p)]);
      }
      metrics.addStep(clearance, &began);
      for (int p : began) {
        if (r.collision_points.size() >= kMaxStoredPoints) break;
        // Where: the middle of the closest surface points, in the upright body frame.
        const auto up = static_cast<std::size_t>(p);
        const auto& ca = desc.capsules[static_cast<std::size_t>(pairs[up].first)];
        const auto& cb = desc.capsules[static_cast<std::size_t>(pairs[up].second)];
        const auto ia = static_cast<std::size_t>(ca.body);
        const auto ib = static_cast<std::size_t>(cb.body);
        const SegmentClosestPoints cp = closestPointsOfSegments(
            origins[ia] + rotations[ia] * toVector(ca.p0), origins[ia] + rotations[ia] * toVector(ca.p1),
            origins[ib] + rotations[ib] * toVector(cb.p0), origins[ib] + rotations[ib] * toVector(cb.p1));
        r.collision_points.push_back({world.time(), p, Rw.transpose() * (0.5 * (cp.point_a + cp.point_b))});
      }
    }
    metrics.addTick(errors, out.status.saturated_joints > 0, motor_limited);
    if (s.record) r.record.min_clearance.push_back(tick_min_clearance);
  }
  const CollisionMetricsResult m = metrics.result();
  r.ticks = ticks;
  r.collision_instances = m.collision_instances;
  r.instances_per_pair = m.instances_per_pair;
  r.steps_in_collision = m.steps_in_collision;
  r.time_in_collision = m.time_in_collision;
  r.pair_time_in_collision = m.pair_time_in_collision;
  r.min_clearance = detector.minimumClearance();
  r.max_penetration = std::max(0.0, -r.min_clearance);
  r.mean_tracking_error = m.mean_tracking_error;
  r.max_tracking_error = m.max_tracking_error;
  r.mean_tracking_error_per_foot = m.mean_tracking_error_per_foot;
  r.max_tracking_error_per_foot = m.max_tracking_error_per_foot;
  r.saturation_ticks = m.saturation_ticks;
  r.motor_limited_ticks = m.motor_limited_ticks;
  r.cbf_infeasible_ticks = controller.infeasibleTicks();
  r.cbf_failed_ticks = controller.failedTicks();
  r.cbf_relaxed_ticks = controller.relaxedTicks();
  r.saturated_fraction = ticks > 0 ? static_cast<double>(r.saturation_ticks) / static_cast<double>(ticks) : 0.0;
  if (ticks > 0) {
    r.mean_cbf_rows = rows_sum / static_cast<double>(ticks);
    r.mean_cbf_active = active_sum / static_cast<double>(ticks);
    r.mean_qp_iterations = iterations_sum / static_cast<double>(ticks);
  }
  r.mean_tick_us = ticks > 0 ? 1e6 * tick_seconds / static_cast<double>(ticks) : 0.0;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace rmpwbc::sim::mc
