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
// Seeds: the only randomness is a small seeded perturbation of the initial joint angles (and so of everything
// after it); a run is a function of its settings and seed (tested).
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

struct TrialSettings {
  CollisionMethod method = CollisionMethod::kNone;
  double alpha = 10.0;             // 1/s: CBF a1 = a2 = alpha; APF and RMP kp = 2 alpha (m/s^2), as the paper
  double duration = 5.0;           // s
  std::uint64_t seed = 1;
  double control_period = 0.001;   // s
  double physics_step = 0.00025;   // s
  double initial_joint_noise = 0.002;  // rad, uniform +- on each joint at t = 0 (seeded)
  Manoeuvre manoeuvre{};
  bool record = false;             // keep the per-tick time series (for plots)
};

// The controller settings of a trial (gains with units and reasons in the .cpp and sim_host/README.md).
collision::FixedBaseCollisionConfig controllerConfig(CollisionMethod method, double alpha);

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
};

struct TrialResult {
  CollisionMethod method = CollisionMethod::kNone;
  double alpha = 0.0;
  double duration = 0.0;
  // A collision instance is one contiguous interval of physics steps during which one pair's capsules overlap
  // (clearance < 0); two pairs overlapping at once are two instances.
  std::int64_t collision_instances = 0;
  std::vector<std::int64_t> instances_per_pair;  // indexed like collisionPairs()
  std::int64_t steps_in_collision = 0;           // physics steps with at least one overlap
  double max_penetration = 0.0;                  // m
  double min_clearance = 0.0;                    // m
  // Tracking error: |p_des - p| of each foot at each control tick, averaged over the ticks and the four feet.
  double mean_tracking_error = 0.0;              // m
  double max_tracking_error = 0.0;               // m
  std::int64_t ticks = 0;
  std::int64_t cbf_infeasible_ticks = 0;         // CBF-QP infeasible (fell back to the nominal acceleration)
  std::int64_t cbf_failed_ticks = 0;             // CBF-QP failed otherwise
  std::int64_t controller_error_ticks = 0;       // any other controller result than kOk (motors off that tick)
  double saturated_fraction = 0.0;               // ticks with at least one torque clamped by the controller
  double mean_tick_us = 0.0;                     // controller update, wall clock
  double wall_seconds = 0.0;
  std::vector<CollisionPoint> collision_points;  // the first kMaxStoredPoints instances
  TrialRecord record;
};
inline constexpr std::size_t kMaxStoredPoints = 4000;

// Throws std::invalid_argument on bad settings (non-positive durations, periods not integer multiples, ...).
TrialResult runTrial(const TrialSettings& settings);

}  // namespace rmpwbc::sim::mc
