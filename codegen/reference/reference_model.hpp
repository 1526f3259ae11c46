// A generic rigid-body model evaluated at run time over the parsed tree: textbook Featherstone recursions with
// 6x6 spatial matrices (ordering [angular; linear], body coordinates) and dynamic Eigen. Slow and simple on
// purpose; used only to check the generated code (test/model/) and by model-eval.
//
// Conventions are those of docs/model-api.md: q = (p_W, quaternion xyzw, joints), v = (base linear velocity and
// angular velocity in the base frame, joint rates); Jacobians world-aligned.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "codegen/urdf/robot_tree.hpp"

namespace rmpwbc::codegen {

class ReferenceModel {
 public:
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  explicit ReferenceModel(RobotTree tree);
  static ReferenceModel fromUrdf(const std::string& path) { return ReferenceModel(parseUrdfFile(path)); }

  [[nodiscard]] const RobotTree& tree() const { return tree_; }
  [[nodiscard]] int numJoints() const { return tree_.numJoints(); }
  [[nodiscard]] int nq() const { return 7 + numJoints(); }
  [[nodiscard]] int nv() const { return 6 + numJoints(); }
  [[nodiscard]] int numBodies() const { return static_cast<int>(tree_.bodies.size()); }

  // Inverse dynamics: tau = M(q) a + bias(q, v) [+ gravity(q)], including the reflected rotor inertia.
  [[nodiscard]] Vector rnea(const Vector& q, const Vector& v, const Vector& a, bool with_gravity) const;
  [[nodiscard]] Matrix massMatrix(const Vector& q) const;  // CRBA
  [[nodiscard]] Vector bias(const Vector& q, const Vector& v) const { return rnea(q, v, Vector::Zero(nv()), false); }
  [[nodiscard]] Vector gravity(const Vector& q) const;

  // World pose of a body.
  [[nodiscard]] Eigen::Isometry3d bodyPose(const Vector& q, int body) const;
  [[nodiscard]] Eigen::Vector3d framePosition(const Vector& q, int frame) const;
  // 6 x nv, world-aligned at the body origin, rows [angular; linear].
  [[nodiscard]] Matrix bodyJacobian(const Vector& q, int body) const;
  // Classical acceleration [angular; linear] of the body origin, world frame, at vdot = 0.
  [[nodiscard]] Vector6 bodyJdotQdot(const Vector& q, const Vector& v, int body) const;
  // Body twist, world-aligned at the body origin [angular; linear].
  [[nodiscard]] Vector6 bodyVelocity(const Vector& q, const Vector& v, int body) const;
  // A point given in the body frame.
  [[nodiscard]] Matrix pointJacobian(const Vector& q, int body, const Eigen::Vector3d& point_body) const;
  [[nodiscard]] Eigen::Vector3d pointJdotQdot(const Vector& q, const Vector& v, int body,
                                              const Eigen::Vector3d& point_body) const;

  [[nodiscard]] Eigen::Vector3d centerOfMass(const Vector& q) const;
  [[nodiscard]] Matrix centerOfMassJacobian(const Vector& q) const;
  [[nodiscard]] double totalMass() const;
  // 0.5 sum v_i^T I_i v_i over the bodies, plus 0.5 sum (gear^2 I_rotor) qd^2 for the reflected rotor inertia.
  [[nodiscard]] double kineticEnergy(const Vector& q, const Vector& v) const;
  [[nodiscard]] double potentialEnergy(const Vector& q) const;  // sum m g z_com, g = 9.81
  // A Coriolis matrix with C(q, v) v = bias(q, v) and Mdot - 2 C skew-symmetric, built body by body in world
  // (inertial) Plucker coordinates: C = sum J_i^T (B_i J_i + I_i Jdot_i) with
  // B_i = 1/2 [ (v_i x*) I_i + (I_i v_i) xbar* - I_i (v_i x) ], where (f xbar*) v = v x* f.
  [[nodiscard]] Matrix coriolisMatrix(const Vector& q, const Vector& v) const;

 private:
  struct Kinematics {
    std::vector<Matrix6> X;        // ^iX_parent (for the base: identity, unused)
    std::vector<Matrix6> X_world;  // ^iX_0 chained to the base (base coordinates)
    std::vector<Eigen::Matrix3d> R;  // body to world
    std::vector<Eigen::Vector3d> p;  // origin in world
  };
  [[nodiscard]] Kinematics kinematics(const Vector& q) const;
  // Spatial velocities and accelerations in body coordinates (no gravity).
  void velocities(const Vector& q, const Vector& v, const Vector& a, std::vector<Vector6>& vel,
                  std::vector<Vector6>& acc) const;

  RobotTree tree_;
  std::vector<Matrix6> inertia_;  // spatial inertia of each body in body coordinates
  Eigen::Matrix<double, 6, 6> base_S_;
};

}  // namespace rmpwbc::codegen
