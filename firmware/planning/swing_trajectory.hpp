// Swing-foot trajectory: minimum-jerk in x and y from lift-off to the footstep; in z a minimum-jerk rise to an apex
// (apex_height above the higher of lift-off and target) at mid-swing and a minimum-jerk descent that lands with zero
// velocity and acceleration. retarget() re-plans from the current position, velocity AND acceleration, so a new
// footstep mid-swing causes no jump in position, velocity or acceleration.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "firmware/planning/quintic_polynomial.hpp"

namespace rmpwbc::planning {

struct SwingParameters {
  double apex_height = 0.05;      // m, above max(lift-off z, target z)
  double min_replan_time = 0.01;  // s, no re-plan closer to touchdown than this (the quintic would get violent)
};

enum class SwingStatus : std::uint8_t {
  kOk,
  kInvalidInput,     // non-finite point/time or duration <= 0: nothing changed
  kTooLateToReplan,  // retarget within min_replan_time of touchdown (or after it): target kept
  kNotStarted,
};

struct SwingSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  double progress = 0.0;                                   // in [0, 1]
};

class SwingTrajectory {
 public:
  [[nodiscard]] static bool validate(const SwingParameters& p) {
    return std::isfinite(p.apex_height) && p.apex_height >= 0.0 && std::isfinite(p.min_replan_time) &&
           p.min_replan_time >= 0.0;
  }
  bool setParameters(const SwingParameters& p) {
    if (!validate(p)) return false;
    parameters_ = p;
    return true;
  }
  [[nodiscard]] const SwingParameters& parameters() const { return parameters_; }
  void reset() { started_ = false; }

  // Starts a swing at time `start_time` (s) from rest at `liftoff` to `target`, landing after `duration` (s).
  SwingStatus start(const Eigen::Vector3d& liftoff, const Eigen::Vector3d& target, double start_time,
                    double duration);
  // Moves the landing point; the remaining trajectory is re-planned from the state at `time`.
  SwingStatus retarget(const Eigen::Vector3d& target, double time);

  [[nodiscard]] SwingSample evaluate(double time) const;
  [[nodiscard]] const Eigen::Vector3d& target() const { return target_; }
  [[nodiscard]] double touchdownTime() const { return start_time_ + duration_; }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] int replanCount() const { return replans_; }

 private:
  SwingParameters parameters_{};
  bool started_ = false;
  double start_time_ = 0.0;
  double duration_ = 0.0;
  double apex_z_ = 0.0;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  // x and y: one quintic each starting at xy_start_time_; z: rise then descent (descent starts at z_descent_start_).
  QuinticPolynomial x_{}, y_{}, z_rise_{}, z_descent_{};
  double xy_start_time_ = 0.0;
  double z_descent_start_ = 0.0;
  int replans_ = 0;
};

}  // namespace rmpwbc::planning
