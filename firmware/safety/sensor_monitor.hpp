// Checks the sensor frame before the controller uses it and marks what cannot be trusted: an IMU that is silent
// (no valid sample, or no newer one), garbage (non-finite, non-unit orientation, rates or accelerations beyond
// the sensor's range) or frozen (bit-identical samples tick after tick); joints with NaN or Inf; motion capture
// that is lost or non-finite. The reaction is to hold the last good value in the frame (so NaN never reaches the
// estimator) and to raise the fault bit; the safety supervisor decides, from the bits, when to stop.
//
// A velocity at the MIT reply's full-scale code (kFaultJointVelocitySaturated, set by the driver) says only "at
// least this fast", and no joint limit lies below what the reply can encode, so the reading alone cannot be
// judged. Its position can: a joint that really moves at least at full scale for saturated_window travels at
// least that speed times the time, and one that travels less than saturated_travel_fraction of it has a velocity
// field that is wrong (a corrupt reply, a motor's broken velocity estimate): kFaultJointVelocityImplausible.
//
// Why frozen detection works: every real IMU sample carries noise in its last bits, so two bit-identical samples
// in a row are already rare and kFrozenTicks of them mean a hung sensor or driver that re-delivers its last
// packet. Why motion capture only degrades: the controller can walk without it (the estimator's velocity is used
// instead), so a lost mocap is flagged but never stops the robot.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/io/sensor_frame.hpp"

namespace rmpwbc::safety {

struct SensorMonitorLimits {
  // Far beyond anything Pat's body survives, inside what a MEMS IMU reports (MicroStrain 3DM-GX5: +-300 deg/s
  // standard, up to +-900 deg/s, = 15.7 rad/s; accelerometer +-8 g to +-20 g): a larger value is garbage.
  double max_angular_rate = 20.0;       // rad/s
  double max_acceleration = 200.0;      // m/s^2 (about 20 g)
  double quaternion_tolerance = 1e-3;   // | |q| - 1 |
  int frozen_ticks = 10;                // bit-identical IMU samples in a row (20 ms at 500 Hz)
  double max_mocap_position = 100.0;    // m from the origin: beyond any motion-capture volume
  // A saturated velocity is judged once it has lasted this long (5 ticks at 500 Hz: a swing knee of Pat's
  // recoverable 30 N pushes reads full scale for longer, and moves accordingly).
  double saturated_window = 0.010;      // s
  // ... against this fraction of the travel it implies: the motor's velocity estimate lags its position by a
  // filter's delay, so a joint that stops inside the window still shows most of the travel.
  double saturated_travel_fraction = 0.5;
};

template <int kJoints>
class SensorMonitor {
 public:
  using Sensors = io::SensorFrame<kJoints>;

  void setLimits(const SensorMonitorLimits& limits) { limits_ = limits; }
  void reset() {
    have_good_imu_ = false;
    have_good_joints_ = false;
    identical_imu_ticks_ = 0;
    have_previous_imu_ = false;
    saturated_.fill(SaturatedRun{});
  }

  // Sets fault bits in `frame` and replaces untrusted IMU and joint values by the last good ones; invalid mocap
  // is marked not valid. No allocation, no exception.
  void check(Sensors& frame) {
    checkImu(frame);
    checkJoints(frame);
    checkMocap(frame);
  }

  [[nodiscard]] int identicalImuTicks() const { return identical_imu_ticks_; }

 private:
  void checkImu(Sensors& frame) {
    io::ImuSample& imu = frame.imu;
    std::uint32_t fault = 0;
    if (!imu.valid || (have_previous_imu_ && imu.timestamp_ns < previous_imu_.timestamp_ns)) {
      fault |= io::kFaultImuStale;
    } else if (!imuPlausible(imu)) {
      fault |= io::kFaultImuInvalid;
    } else {
      // Frozen: the same bits again (timestamp included: a driver re-delivering its last packet).
      const bool identical = have_previous_imu_ && sameBits(imu, previous_imu_);
      identical_imu_ticks_ = identical ? identical_imu_ticks_ + 1 : 0;
      if (identical_imu_ticks_ >= limits_.frozen_ticks) fault |= io::kFaultImuFrozen;
      previous_imu_ = imu;
      have_previous_imu_ = true;
    }
    if (fault == 0) {
      last_good_imu_ = imu;
      have_good_imu_ = true;
      return;
    }
    frame.fault_flags |= fault;
    if (have_good_imu_) {
      imu = last_good_imu_;
    } else {
      imu = io::ImuSample{};  // identity attitude, zero rates: finite, and flagged
    }
  }

  void checkJoints(Sensors& frame) {
    bool bad = false;
    for (int j = 0; j < kJoints; ++j) {
      const bool finite = std::isfinite(frame.joint_position[j]) && std::isfinite(frame.joint_velocity[j]) &&
                          std::isfinite(frame.joint_torque[j]);
      if (finite) continue;
      bad = true;
      frame.joint_fault[j] |= io::kFaultJointInvalid;
      frame.joint_position[j] = have_good_joints_ ? last_position_[j] : 0.0;
      frame.joint_velocity[j] = have_good_joints_ ? last_velocity_[j] : 0.0;
      frame.joint_torque[j] = 0.0;
    }
    if (bad) {
      frame.fault_flags |= io::kFaultJointInvalid;
      return;
    }
    last_position_ = frame.joint_position;
    last_velocity_ = frame.joint_velocity;
    have_good_joints_ = true;
    checkSaturatedVelocities(frame);
  }

  // Per joint, over a run of saturated readings: the travel the readings imply (their integral over the frames'
  // time steps) against the position's change since the run began.
  void checkSaturatedVelocities(Sensors& frame) {
    // In whole nanoseconds, so that the tick a run is first judged on does not depend on rounding.
    const auto window_ns = static_cast<std::int64_t>(std::llround(limits_.saturated_window * 1e9));
    for (int j = 0; j < kJoints; ++j) {
      SaturatedRun& run = saturated_[static_cast<std::size_t>(j)];
      if ((frame.joint_fault[j] & io::kFaultJointVelocitySaturated) == 0) {
        run.active = false;
        continue;
      }
      if (!run.active) {
        run = SaturatedRun{true, frame.timestamp_ns, frame.timestamp_ns, frame.joint_position[j], 0.0};
        continue;
      }
      const std::int64_t dt_ns = frame.timestamp_ns - run.last_ns;
      run.last_ns = frame.timestamp_ns;
      if (dt_ns > 0) run.implied_travel += frame.joint_velocity[j] * (1e-9 * static_cast<double>(dt_ns));
      if (frame.timestamp_ns - run.start_ns < window_ns) continue;
      const double travel = frame.joint_position[j] - run.start_position;
      const double along = run.implied_travel >= 0.0 ? travel : -travel;
      if (!(along >= limits_.saturated_travel_fraction * std::abs(run.implied_travel))) {
        frame.joint_fault[j] |= io::kFaultJointVelocityImplausible;
        frame.fault_flags |= io::kFaultJointVelocityImplausible;
      }
    }
  }

  void checkMocap(Sensors& frame) {
    io::MocapSample& m = frame.mocap;
    if (!m.valid) {
      frame.fault_flags |= io::kFaultMocapStale;
      return;
    }
    if (!m.position.allFinite() || !m.velocity.allFinite() ||
        !(m.position.cwiseAbs().maxCoeff() <= limits_.max_mocap_position)) {
      frame.fault_flags |= io::kFaultMocapInvalid;
      m.valid = false;  // the controller then uses its own estimate
    }
  }

  bool imuPlausible(const io::ImuSample& imu) const {
    const double n = imu.orientation.coeffs().norm();
    if (!std::isfinite(n) || !(std::abs(n - 1.0) <= limits_.quaternion_tolerance)) return false;
    if (!imu.angular_velocity.allFinite() || !imu.linear_acceleration.allFinite()) return false;
    return imu.angular_velocity.cwiseAbs().maxCoeff() <= limits_.max_angular_rate &&
           imu.linear_acceleration.cwiseAbs().maxCoeff() <= limits_.max_acceleration;
  }

  static bool sameBits(const io::ImuSample& a, const io::ImuSample& b) {
    return a.timestamp_ns == b.timestamp_ns ||
           (std::memcmp(a.orientation.coeffs().data(), b.orientation.coeffs().data(), 4 * sizeof(double)) == 0 &&
            std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), 3 * sizeof(double)) == 0 &&
            std::memcmp(a.linear_acceleration.data(), b.linear_acceleration.data(), 3 * sizeof(double)) == 0);
  }

  SensorMonitorLimits limits_{};
  io::ImuSample last_good_imu_{};
  io::ImuSample previous_imu_{};
  bool have_good_imu_ = false;
  bool have_previous_imu_ = false;
  int identical_imu_ticks_ = 0;
  typename Sensors::JointVector last_position_ = Sensors::JointVector::Zero();
  typename Sensors::JointVector last_velocity_ = Sensors::JointVector::Zero();
  bool have_good_joints_ = false;
  struct SaturatedRun {
    bool active = false;
    std::int64_t start_ns = 0;
    std::int64_t last_ns = 0;  // the run's latest frame: the readings are integrated over the frames' own steps
    double start_position = 0.0;
    double implied_travel = 0.0;  // rad, the integral of the saturated readings
  };
  std::array<SaturatedRun, static_cast<std::size_t>(kJoints)> saturated_{};
};

}  // namespace rmpwbc::safety
