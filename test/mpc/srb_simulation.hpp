// A single-rigid-body simulation for the MPC tests and benchmarks: point-foot forces applied at the feet, explicit
// integration at 1 ms, orientation integrated on SO(3). Independent of the MPC's linearised model.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "firmware/mpc/srb_types.hpp"

namespace rmpwbc::mpc::test {

struct SrbSimulation {
  SrbParameters parameters{};
  Eigen::Vector3d position = Eigen::Vector3d(0.0, 0.0, 0.40);
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body to world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // world

  void step(const std::array<Eigen::Vector3d, kNumFeet>& forces, const std::array<Eigen::Vector3d, kNumFeet>& feet,
            double dt) {
    Eigen::Vector3d force(0.0, 0.0, -parameters.mass * parameters.gravity);
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    for (std::size_t f = 0; f < forces.size(); ++f) {
      force += forces[f];
      torque += (feet[f] - position).cross(forces[f]);
    }
    const Eigen::Matrix3d inertia = rotation * parameters.inertia * rotation.transpose();
    const Eigen::Vector3d angular_acceleration =
        inertia.inverse() * (torque - angular_velocity.cross(inertia * angular_velocity));
    velocity += dt * force / parameters.mass;
    position += dt * velocity;
    angular_velocity += dt * angular_acceleration;
    const double angle = angular_velocity.norm() * dt;
    if (angle > 0.0) {
      rotation = Eigen::AngleAxisd(angle, angular_velocity.normalized()).toRotationMatrix() * rotation;
    }
  }

  [[nodiscard]] SrbState state() const {
    SrbState s;
    s.position = position;
    s.linear_velocity = velocity;
    s.angular_velocity = angular_velocity;
    const Eigen::Matrix3d& r = rotation;
    s.rpy = Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)),
                            std::atan2(r(1, 0), r(0, 0)));
    return s;
  }

  void setRpy(const Eigen::Vector3d& rpy) {
    rotation = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  }
};

}  // namespace rmpwbc::mpc::test
