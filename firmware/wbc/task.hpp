// The common shape of every task of the hierarchy, whatever its kind.
//
// A task is a map x(q) with Jacobian J (rows x nv), curvature term Jdot*qdot, and the two things the two
// controllers ask of it:
//   acceleration level: xdd_cmd = xdd_des + Kp (x_des - x) + Kd (xd_des - xd)   (the paper's PD policy)
//   kinematics level:   position_error = x_des (-) x and velocity_des = xd_des   (Kim et al.'s delta-q, qdot)
// Row count is a runtime value up to kMaxRows (fixed-maximum-size Eigen storage: no allocation), so contacts,
// 3-D and 6-D tasks share one type and the hierarchy core never changes when a task kind is added.
#pragma once

#include <Eigen/Core>

namespace rmpwbc::wbc {

inline constexpr int kMaxTaskRows = 6;

template <int kNv, int kMaxRows = kMaxTaskRows>
struct TaskState {
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kNv, Eigen::ColMajor, kMaxRows, kNv>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;

  Jacobian J;
  Vector jdot_qdot;
  Vector xdd_cmd;         // commanded task acceleration (acceleration-level hierarchy)
  Vector position_error;  // x_des (-) x, the kinematics-level hierarchy's delta x
  Vector velocity_des;    // xd_des, the kinematics-level hierarchy's velocity target

  void resize(int rows) {
    J.setZero(rows, kNv);
    jdot_qdot.setZero(rows);
    xdd_cmd.setZero(rows);
    position_error.setZero(rows);
    velocity_des.setZero(rows);
  }
  [[nodiscard]] int rows() const { return static_cast<int>(J.rows()); }
};

// Per-axis PD gains for 3-D tasks: Kp in 1/s^2, Kd in 1/s (accelerations per unit error).
struct TaskGains {
  Eigen::Vector3d kp = Eigen::Vector3d::Constant(50.0);
  Eigen::Vector3d kd = Eigen::Vector3d::Constant(1.0);
};

// xdd_cmd = xdd_des + Kp e + Kd (xd_des - xd), with e = x_des (-) x already formed by the task.
inline Eigen::Vector3d pdAcceleration(const Eigen::Vector3d& xdd_des, const Eigen::Vector3d& error,
                                      const Eigen::Vector3d& xd_des, const Eigen::Vector3d& xd, const TaskGains& g) {
  return xdd_des + g.kp.cwiseProduct(error) + g.kd.cwiseProduct(xd_des - xd);
}

}  // namespace rmpwbc::wbc
