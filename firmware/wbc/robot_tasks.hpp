// The built-in tasks, evaluated from the generated robot model (docs/model-api.md), and the interface a new task
// implements to join the hierarchy without any change to the core.
//
// Frames: every task is expressed in the world frame. The body Jacobian is world-aligned with rows
// [angular; linear], so the orientation task's velocity is the base's world-frame angular velocity omega_W and its
// error is the rotation vector e = log(R_des R^T) (the world-frame rotation that takes the current base
// orientation R to the desired R_des); for small errors J_ori * delta_q = e moves R to R_des.
#pragma once

#include <Eigen/Core>

#include "firmware/wbc/so3.hpp"
#include "firmware/wbc/task.hpp"

namespace rmpwbc::wbc {

// A task of the hierarchy: fills a TaskState from the model data (J, Jdot*qdot, xdd_cmd, position error, velocity
// target). Implementations hold their own references and gains; evaluate() must not allocate.
template <class Robot>
class TaskSource {
 public:
  virtual ~TaskSource() = default;
  virtual void evaluate(const typename Robot::Data& d, TaskState<Robot::kNv>& out) const = 0;
};

struct OrientationReference {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();     // desired base-to-world rotation
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // world frame, rad/s
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();
};

struct PointReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

template <class Robot>
class BodyOrientationTask final : public TaskSource<Robot> {
 public:
  OrientationReference reference{};
  TaskGains gains{};
  void evaluate(const typename Robot::Data& d, TaskState<Robot::kNv>& out) const override {
    typename Robot::BodyJacobian Jb;
    Robot::bodyJacobian(d, 0, Jb);
    Eigen::Matrix<double, 6, 1> a;
    Robot::bodyJdotQdot(d, 0, a);
    out.resize(3);
    out.J = Jb.template topRows<3>();
    out.jdot_qdot = a.template head<3>();
    const Eigen::Vector3d e = rotationLog(reference.rotation * d.body_rotation[0].transpose());
    out.position_error = e;
    out.velocity_des = reference.angular_velocity;
    out.xdd_cmd = pdAcceleration(reference.angular_acceleration, e, reference.angular_velocity,
                                 d.body_angular_velocity[0], gains);
  }
};

template <class Robot>
class BodyPositionTask final : public TaskSource<Robot> {
 public:
  PointReference reference{};
  TaskGains gains{};
  void evaluate(const typename Robot::Data& d, TaskState<Robot::kNv>& out) const override {
    typename Robot::BodyJacobian Jb;
    Robot::bodyJacobian(d, 0, Jb);
    Eigen::Matrix<double, 6, 1> a;
    Robot::bodyJdotQdot(d, 0, a);
    out.resize(3);
    out.J = Jb.template bottomRows<3>();
    out.jdot_qdot = a.template tail<3>();
    const Eigen::Vector3d e = reference.position - d.body_position[0];
    out.position_error = e;
    out.velocity_des = reference.velocity;
    out.xdd_cmd = pdAcceleration(reference.acceleration, e, reference.velocity, d.body_linear_velocity[0], gains);
  }
};

template <class Robot>
class FootPositionTask final : public TaskSource<Robot> {
 public:
  int foot = 0;
  PointReference reference{};
  TaskGains gains{Eigen::Vector3d::Constant(300.0), Eigen::Vector3d::Constant(15.0)};
  void evaluate(const typename Robot::Data& d, TaskState<Robot::kNv>& out) const override {
    const auto f = static_cast<std::size_t>(foot);
    out.resize(3);
    out.J = d.foot_jacobian[f];
    out.jdot_qdot = d.foot_jdot_qdot[f];
    const Eigen::Vector3d e = reference.position - d.foot_position[f];
    const Eigen::Vector3d xd = d.foot_jacobian[f] * d.v;
    out.position_error = e;
    out.velocity_des = reference.velocity;
    out.xdd_cmd = pdAcceleration(reference.acceleration, e, reference.velocity, xd, gains);
  }
};

}  // namespace rmpwbc::wbc
