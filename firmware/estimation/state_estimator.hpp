// Floating-base state estimation for a point-foot robot: orientation and angular velocity from the IMU, base
// position and velocity from a linear Kalman filter over leg kinematics and the contact state, and the CoM
// velocity the footstep planner needs from motion capture (low-passed), as in the paper (section III-D).
//
// The Kalman filter's state is x = [p, v, p_foot_1 .. p_foot_F] (world frame). Prediction integrates the IMU's
// specific force rotated to the world; a foot in contact is assumed fixed (small process noise), a swing foot
// free (large process noise). Measurements per foot: its position relative to the base from forward kinematics
// (p_foot - p = R r(q)), its velocity zero when in contact (v = -R(omega x r + J qd)), and its height zero when in
// contact (flat ground at z = 0). Measurements of swing feet get a large variance instead of being removed, so
// every matrix keeps its compile-time size.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "firmware/estimation/euler_zyx.hpp"
#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::estimation {

struct EstimatorSettings {
  double dt = 0.002;                       // s, control period
  double process_position = 0.02;          // m/sqrt(s): position random walk
  double process_velocity = 0.5;           // m/s/sqrt(s): unmodelled acceleration (IMU noise, bias)
  double process_foot_contact = 0.002;     // m/sqrt(s): stance-foot slip
  double process_foot_swing = 10.0;        // m/sqrt(s): swing foot is unconstrained
  double measure_foot_position = 0.002;    // m: kinematics error (encoders, link lengths)
  double measure_foot_velocity = 0.05;     // m/s: contact velocity, encoder-derivative noise
  double measure_foot_height = 0.005;      // m: ground height
  double measure_swing = 100.0;            // scale applied to the std. dev. of measurements of swing feet
  double mocap_cutoff_hz = 50.0;           // low-pass of the motion-capture velocity (paper's hardware setting)
  double gravity = 9.81;
};

template <class Robot>
struct StateEstimate {
  typename Robot::ConfigVector q = Robot::ConfigVector::Zero();   // model convention (docs/model-api.md)
  typename Robot::TangentVector v = Robot::TangentVector::Zero();
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();        // world
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();        // world
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();    // body to world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // body frame
  Eigen::Vector3d planner_com_velocity = Eigen::Vector3d::Zero(); // world; mocap low-passed (or the KF's if absent)
  double roll = 0.0, pitch = 0.0, yaw = 0.0;                      // ZYX Euler angles of base_rotation
  bool initialized = false;
};

template <class Robot>
class StateEstimator {
 public:
  static constexpr int kFeet = Robot::kNumFeet;
  static constexpr int kJoints = Robot::kNumJoints;
  static constexpr int kStates = 6 + 3 * kFeet;
  static constexpr int kMeasurements = 7 * kFeet;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using MeasurementVector = Eigen::Matrix<double, kMeasurements, 1>;
  using MeasurementMatrix = Eigen::Matrix<double, kMeasurements, kStates>;

  explicit StateEstimator(const EstimatorSettings& settings = {}) : settings_(settings) { buildMeasurementMatrix(); }

  void setSettings(const EstimatorSettings& settings) { settings_ = settings; }
  [[nodiscard]] const EstimatorSettings& settings() const { return settings_; }

  // Starts the filter at a known base position (e.g. from motion capture or the standing height), at rest.
  void reset(const Eigen::Vector3d& base_position) {
    x_.setZero();
    x_.template head<3>() = base_position;
    P_.setIdentity();
    P_ *= 1e-4;
    initialize_feet_ = true;
    estimate_ = StateEstimate<Robot>{};
    estimate_.base_position = base_position;
    mocap_velocity_filtered_.setZero();
    mocap_filter_started_ = false;
  }

  // One tick. `contact[f]` is the gait's (or a contact detector's) belief that foot f is on the ground.
  const StateEstimate<Robot>& update(const io::SensorFrame<kJoints>& sensors, const std::array<bool, kFeet>& contact) {
    StateEstimate<Robot>& e = estimate_;
    const Eigen::Matrix3d R = sensors.imu.orientation.normalized().toRotationMatrix();
    const Eigen::Vector3d omega = sensors.imu.angular_velocity;
    e.base_rotation = R;
    e.angular_velocity = omega;
    const Eigen::Vector3d euler = eulerZyx(R);
    e.yaw = euler.x();
    e.pitch = euler.y();
    e.roll = euler.z();

    // Foot positions and velocities relative to the base, from kinematics with the base at the origin.
    typename Robot::ConfigVector q_local = Robot::ConfigVector::Zero();
    q_local[6] = 1.0;
    q_local.template tail<kJoints>() = sensors.joint_position;
    typename Robot::TangentVector v_local = Robot::TangentVector::Zero();
    v_local.template segment<3>(3) = omega;
    v_local.template tail<kJoints>() = sensors.joint_velocity;
    Robot::updateKinematics(kinematics_, q_local, v_local);
    Robot::computeFootKinematics(kinematics_);

    const double dt = settings_.dt;
    if (initialize_feet_) {
      for (int f = 0; f < kFeet; ++f) {
        x_.template segment<3>(6 + 3 * f) = x_.template head<3>() + R * kinematics_.foot_position[f];
      }
      initialize_feet_ = false;
    }

    // Predict.
    const Eigen::Vector3d accel_world =
        R * sensors.imu.linear_acceleration + Eigen::Vector3d(0.0, 0.0, -settings_.gravity);
    x_.template head<3>() += dt * x_.template segment<3>(3) + 0.5 * dt * dt * accel_world;
    x_.template segment<3>(3) += dt * accel_world;
    StateMatrix F = StateMatrix::Identity();
    F.template block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
    StateVector q_diag;
    q_diag.template head<3>().setConstant(sq(settings_.process_position) * dt);
    q_diag.template segment<3>(3).setConstant(sq(settings_.process_velocity) * dt);
    for (int f = 0; f < kFeet; ++f) {
      const double s = contact[f] ? settings_.process_foot_contact : settings_.process_foot_swing;
      q_diag.template segment<3>(6 + 3 * f).setConstant(sq(s) * dt);
    }
    P_ = F * P_ * F.transpose();
    P_.diagonal() += q_diag;

    // Measure.
    MeasurementVector y;
    MeasurementVector r_diag;
    for (int f = 0; f < kFeet; ++f) {
      const Eigen::Vector3d rel = R * kinematics_.foot_position[f];
      const Eigen::Vector3d rel_velocity = R * (kinematics_.foot_jacobian[f] * v_local);
      const double scale = contact[f] ? 1.0 : settings_.measure_swing;
      y.template segment<3>(3 * f) = rel;
      y.template segment<3>(3 * kFeet + 3 * f) = -rel_velocity;
      y[6 * kFeet + f] = 0.0;
      r_diag.template segment<3>(3 * f).setConstant(sq(settings_.measure_foot_position));
      r_diag.template segment<3>(3 * kFeet + 3 * f).setConstant(sq(scale * settings_.measure_foot_velocity));
      r_diag[6 * kFeet + f] = sq(scale * settings_.measure_foot_height);
    }
    const MeasurementVector innovation = y - H_ * x_;
    Eigen::Matrix<double, kMeasurements, kMeasurements> S = H_ * P_ * H_.transpose();
    S.diagonal() += r_diag;
    const Eigen::Matrix<double, kStates, kMeasurements> PHt = P_ * H_.transpose();
    llt_.compute(S);
    if (llt_.info() == Eigen::Success) {
      // K = P H^T S^-1, applied without forming S^-1.
      const Eigen::Matrix<double, kMeasurements, kStates> Kt = llt_.solve(PHt.transpose());
      x_ += Kt.transpose() * innovation;
      P_ -= Kt.transpose() * PHt.transpose();
      P_ = 0.5 * (P_ + P_.transpose());
    }

    e.base_position = x_.template head<3>();
    e.base_velocity = x_.template segment<3>(3);
    e.q.template head<3>() = e.base_position;
    const Eigen::Quaterniond quat(R);
    e.q.template segment<4>(3) = quat.coeffs();
    e.q.template tail<kJoints>() = sensors.joint_position;
    e.v.template head<3>() = R.transpose() * e.base_velocity;
    e.v.template segment<3>(3) = omega;
    e.v.template tail<kJoints>() = sensors.joint_velocity;

    if (sensors.mocap.valid) {
      const double alpha = lowPassAlpha();
      if (!mocap_filter_started_) {
        mocap_velocity_filtered_ = sensors.mocap.velocity;
        mocap_filter_started_ = true;
      } else {
        mocap_velocity_filtered_ += alpha * (sensors.mocap.velocity - mocap_velocity_filtered_);
      }
      e.planner_com_velocity = mocap_velocity_filtered_;
    } else {
      e.planner_com_velocity = e.base_velocity;
    }
    e.initialized = true;
    return e;
  }

  // For comparison runs: replace the estimate by a given (e.g. the simulator's true) state.
  void overrideEstimate(const StateEstimate<Robot>& truth) { estimate_ = truth; }

  [[nodiscard]] const StateEstimate<Robot>& estimate() const { return estimate_; }
  [[nodiscard]] const StateMatrix& covariance() const { return P_; }

 private:
  static double sq(double x) { return x * x; }

  double lowPassAlpha() const {
    const double tau = 1.0 / (2.0 * std::numbers::pi * settings_.mocap_cutoff_hz);
    return settings_.dt / (settings_.dt + tau);
  }

  void buildMeasurementMatrix() {
    H_.setZero();
    for (int f = 0; f < kFeet; ++f) {
      H_.template block<3, 3>(3 * f, 0) = -Eigen::Matrix3d::Identity();
      H_.template block<3, 3>(3 * f, 6 + 3 * f) = Eigen::Matrix3d::Identity();
      H_.template block<3, 3>(3 * kFeet + 3 * f, 3) = Eigen::Matrix3d::Identity();
      H_(6 * kFeet + f, 6 + 3 * f + 2) = 1.0;
    }
  }

  EstimatorSettings settings_;
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
  MeasurementMatrix H_;
  Eigen::LLT<Eigen::Matrix<double, kMeasurements, kMeasurements>> llt_;
  typename Robot::Data kinematics_{};
  StateEstimate<Robot> estimate_{};
  Eigen::Vector3d mocap_velocity_filtered_ = Eigen::Vector3d::Zero();
  bool mocap_filter_started_ = false;
  bool initialize_feet_ = true;
};

}  // namespace rmpwbc::estimation
