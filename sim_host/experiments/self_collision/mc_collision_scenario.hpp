// Mini Cheetah's high-speed self-collision experiment (the paper's "High-speed self-collision avoidance", Fig. 5
// and Fig. 6): the robot welded upside down at a fixed pose, its four feet tracking a fast crossing manoeuvre
// (one cycle 0.05 s, repeated for 5 s) under one of four collision-avoidance methods on the same whole-body
// controller (firmware/collision/fixed_base_collision_controller.hpp).
//
// The manoeuvre (body frame of the upright robot, x forward, y left; the legs point along the body's -z). Each
// foot circles in a horizontal plane around a point near the body's middle:
//   p_i(t) = ( sx_i (cx - ax sin(phi)),  sy_i (cy - ay cos(phi)),  -height ),  phi = w t + phi_0,  w = 2 pi / period
// with sx = +1 front / -1 hind and sy = +1 left / -1 right. At phi = 0 the left and right feet are closest
// (y = +-(cy - ay)), a quarter cycle later the front and hind feet (x = +-(cx - ax)); half a cycle later each pair
// is furthest apart. With the defaults the centres come to 2 (cx - ax) = 1.0 cm and 2 (cy - ay) = 2.6 cm, while
// the shanks are 3.0 cm thick together: without avoidance the shanks of each side and of each end overlap once a
// cycle, 4 pairs x 20 cycles/s, and the tracking is torque-limited.
//
// Actuation: direct torque (the controller's joint torques, held over the control period, clamped per physics
// step by the Mini Cheetah motors' torque-speed envelope: peak current and 24 V supply with back-EMF, from the
// data sheet). Not the emulated MIT-mode motors: at 20 cycles a second the experiment is about the controllers'
// torques, and a joint PD around a q_des would be a fifth controller in the loop (the paper's comparison is of
// the WBC-level methods). Control 1 kHz, physics 0.25 ms (dWorldStep), no ground, gravity on.
//
// Seeds: what a seed varies is SeedVariation's (each draw uniform within its stated range, or Gaussian for the
// sensor noise, from its own stream of the run's seed): the initial joint angles and rates, noise on the joint
// angles and rates the controller reads (the true state is what the physics, the detector and the tracking
// error use), and the manoeuvre's start phase and amplitude. The original sweep's variation is the joint angles
// only (+-2 mrad); the tuning's is wider (mc_collision_tuning.hpp). A run is a function of its settings and seed
// (tested).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "firmware/wbc/robot_tasks.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"
#include "sim_host/experiments/self_collision/mc_collision_controller.hpp"
#include "sim_host/experiments/self_collision/mc_collision_metrics.hpp"
#include "sim_host/experiments/self_collision/mc_collision_params.hpp"

namespace rmpwbc::sim::mc {

inline constexpr int kNumFeet = Robot::kNumFeet;
inline constexpr int kNumJoints = Robot::kNumJoints;
using collision::CollisionMethod;

// The pairs above as (capsule a, capsule b) indices into Robot::kDescription.capsules.
std::vector<std::pair<int, int>> collisionPairs();

struct Manoeuvre {
  double period = 0.05;   // s, one cycle (paper: (a) to (d) and back in 0.05 s)
  double cx = 0.030;      // m, centre of each foot's circle from the body's middle, forward / backward
  double cy = 0.025;      // m, ... to the left / right
  double ax = 0.025;      // m, amplitude along x
  double ay = 0.012;      // m, amplitude along y
  double height = 0.28;   // m, feet below the (upright) body frame, i.e. above it when inverted
  // rad, phase at t = 0: 5 pi / 4 starts with every pair apart (sin = cos = -0.71), collision-free.
  double start_phase = 3.9269908169872414;
};

// Desired foot positions, velocities, accelerations at time t in the upright body frame (leg order FR FL HR HL).
void manoeuvreFeet(const Manoeuvre& m, double t, std::array<wbc::PointReference, kNumFeet>& feet);

// The welded pose: the body upside down (rotated by pi about its x axis), its origin at the world origin.
Eigen::Matrix3d weldedRotation();

// The robot on the manoeuvre at time t: welded pose, feet on their targets (Gauss-Newton on the generated model),
// joint rates that give the targets' velocities. Throws if that needs joint angles outside the limits.
void manoeuvreState(const Manoeuvre& m, double t, Robot::ConfigVector& q, Robot::TangentVector& v);

// What a seed varies, with the ranges it varies within. Zero switches a variation off.
struct SeedVariation {
  double joint_angle = 0.002;      // rad, uniform +- on each joint's initial angle
  double joint_rate = 0.0;         // rad/s, uniform +- on each joint's initial rate
  double sensor_angle_noise = 0.0; // rad, standard deviation of the noise on the angles the controller reads
  double sensor_rate_noise = 0.0;  // rad/s, ... on the rates
  double phase = 0.0;              // rad, uniform +- on the manoeuvre's start phase
  double amplitude = 0.0;          // (-), the manoeuvre's amplitudes ax, ay scaled by a uniform 1 +- this
};

struct TrialSettings {
  CollisionMethod method = CollisionMethod::kNone;
  MethodParams params = paramsFromAlpha(10.0);  // every method's parameters (only `method`'s are used)
  // 1/s, the gain this trial stands for on Fig. 6's axis (the original sweep's coupling); NaN for tuned settings.
  double alpha = 10.0;
  double duration = 5.0;           // s
  std::uint64_t seed = 1;
  double control_period = 0.001;   // s
  double physics_step = 0.00025;   // s
  SeedVariation variation{};
  Manoeuvre manoeuvre{};
  bool record = false;             // keep the per-tick time series (for plots)
  bool record_states = false;      // keep the true (q, v) of every tick (the scaling benchmark replays them)
};

// alpha and the paper's coupling on the trial's parameters (paramsFromAlpha).
void setAlpha(TrialSettings& s, double alpha);

// The manoeuvre this seed runs: start phase and amplitudes drawn within `variation` (mc_collision_scenario.cpp).
Manoeuvre seededManoeuvre(const Manoeuvre& m, const SeedVariation& variation, std::uint64_t seed);

struct CollisionPoint {
  double time = 0.0;                                   // s, start of the instance
  int pair = 0;                                        // index into collisionPairs()
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // m, upright body frame, middle of the surface points
};

struct TrialRecord {  // per control tick (record = true)
  std::vector<double> time;
  std::vector<std::array<Eigen::Vector3d, kNumFeet>> desired;  // upright body frame
  std::vector<std::array<Eigen::Vector3d, kNumFeet>> actual;
  std::vector<double> min_clearance;  // m, over all pairs (physics state at the tick)
  std::vector<double> tick_seconds;   // controller update wall time
  std::vector<Robot::ConfigVector> q;   // record_states: true state at the tick
  std::vector<Robot::TangentVector> v;
};

struct TrialResult {
  CollisionMethod method = CollisionMethod::kNone;
  double alpha = 0.0;
  MethodParams params{};
  std::uint64_t seed = 0;
  double period = 0.0;             // s, the manoeuvre's
  double duration = 0.0;
  // A collision instance is one contiguous interval of physics steps during which one pair's capsules overlap
  // (clearance < 0); two pairs overlapping at once are two instances.
  std::int64_t collision_instances = 0;
  std::vector<std::int64_t> instances_per_pair;  // indexed like collisionPairs()
  std::int64_t steps_in_collision = 0;           // physics steps with at least one overlap
  double time_in_collision = 0.0;                // s, steps_in_collision x physics step
  double pair_time_in_collision = 0.0;           // s, summed over pairs
  double max_penetration = 0.0;                  // m
  double min_clearance = 0.0;                    // m
  // Tracking error: |p_des - p| of each foot at each control tick, averaged over the ticks and the four feet.
  double mean_tracking_error = 0.0;              // m
  double max_tracking_error = 0.0;               // m
  std::array<double, kNumFeet> mean_tracking_error_per_foot{};  // m, leg order FR FL HR HL
  std::array<double, kNumFeet> max_tracking_error_per_foot{};
  std::int64_t ticks = 0;
  std::int64_t cbf_infeasible_ticks = 0;         // CBF-QP infeasible (fell back to the nominal acceleration)
  std::int64_t cbf_failed_ticks = 0;             // CBF-QP failed otherwise
  std::int64_t cbf_relaxed_ticks = 0;            // slack CBF: at least one barrier row relaxed
  std::int64_t controller_error_ticks = 0;       // any other controller result than kOk (motors off that tick)
  std::int64_t saturation_ticks = 0;             // ticks with at least one torque clamped by the controller
  std::int64_t motor_limited_ticks = 0;          // ticks on which the motor envelope cut a commanded torque
  std::int64_t torque_projected_ticks = 0;       // torque limits for all: none/APF/RMP projected onto the box
  double saturated_fraction = 0.0;               // saturation_ticks / ticks
  // CBF-QP: barrier rows built, rows active at the solution, solver iterations (mean over ticks, max).
  double mean_cbf_rows = 0.0, mean_cbf_active = 0.0, mean_qp_iterations = 0.0;
  int max_cbf_rows = 0, max_cbf_active = 0, max_qp_iterations = 0;
  double mean_tick_us = 0.0;                     // controller update, wall clock
  double wall_seconds = 0.0;
  std::vector<CollisionPoint> collision_points;  // the first kMaxStoredPoints instances
  TrialRecord record;
};
inline constexpr std::size_t kMaxStoredPoints = 4000;

// Throws std::invalid_argument on bad settings (non-positive durations, periods not integer multiples, ...).
TrialResult runTrial(const TrialSettings& settings);

}  // namespace rmpwbc::sim::mc
