#include "codegen/reference/reference_model.hpp"

#include <cmath>

namespace rmpwbc::codegen {

namespace {

using Matrix6 = ReferenceModel::Matrix6;
using Vector6 = ReferenceModel::Vector6;

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

// Plucker transform from frame A to frame B coordinates: E rotates A coordinates into B, r is B's origin in A.
Matrix6 plucker(const Eigen::Matrix3d& E, const Eigen::Vector3d& r) {
  Matrix6 X = Matrix6::Zero();
  X.topLeftCorner<3, 3>() = E;
  X.bottomRightCorner<3, 3>() = E;
  X.bottomLeftCorner<3, 3>() = -E * skew(r);
  return X;
}

Matrix6 crm(const Vector6& v) {  // motion cross product v x
  Matrix6 m = Matrix6::Zero();
  m.topLeftCorner<3, 3>() = skew(v.head<3>());
  m.bottomRightCorner<3, 3>() = skew(v.head<3>());
  m.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  return m;
}

Matrix6 crf(const Vector6& v) { return -crm(v).transpose(); }

Vector6 jointAxis(const TreeBody& b) {
  Vector6 s = Vector6::Zero();
  s.head<3>() = b.axis;
  return s;
}

Eigen::Matrix3d baseRotation(const Eigen::VectorXd& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
}

}  // namespace

ReferenceModel::ReferenceModel(RobotTree tree) : tree_(std::move(tree)) {
  for (const TreeBody& b : tree_.bodies) {
    Matrix6 I = Matrix6::Zero();
    const Eigen::Matrix3d C = skew(b.com);
    I.topLeftCorner<3, 3>() = b.inertia + b.mass * C * C.transpose();
    I.topRightCorner<3, 3>() = b.mass * C;
    I.bottomLeftCorner<3, 3>() = b.mass * C.transpose();
    I.bottomRightCorner<3, 3>() = b.mass * Eigen::Matrix3d::Identity();
    inertia_.push_back(I);
  }
  // Base generalised velocity (v_lin, omega) -> spatial velocity [omega; v_lin].
  base_S_.setZero();
  base_S_.topRightCorner<3, 3>().setIdentity();
  base_S_.bottomLeftCorner<3, 3>().setIdentity();
}

ReferenceModel::Kinematics ReferenceModel::kinematics(const Vector& q) const {
  const int n = numBodies();
  Kinematics k;
  k.X.resize(static_cast<std::size_t>(n), Matrix6::Identity());
  k.X_world.resize(static_cast<std::size_t>(n), Matrix6::Identity());
  k.R.resize(static_cast<std::size_t>(n));
  k.p.resize(static_cast<std::size_t>(n));
  k.R[0] = baseRotation(q);
  k.p[0] = q.head<3>();
  for (int i = 1; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeBody& b = tree_.bodies[ui];
    const auto up = static_cast<std::size_t>(b.parent);
    const Eigen::Matrix3d Rj = Eigen::AngleAxisd(q[6 + i], b.axis).toRotationMatrix();
    const Eigen::Matrix3d E = b.joint_rotation * Rj;  // child -> parent
    k.X[ui] = plucker(E.transpose(), b.joint_translation);
    k.X_world[ui] = k.X[ui] * k.X_world[up];
    k.R[ui] = k.R[up] * E;
    k.p[ui] = k.p[up] + k.R[up] * b.joint_translation;
  }
  return k;
}

void ReferenceModel::velocities(const Vector& q, const Vector& v, const Vector& a, std::vector<Vector6>& vel,
                                std::vector<Vector6>& acc) const {
  const Kinematics k = kinematics(q);
  const int n = numBodies();
  vel.assign(static_cast<std::size_t>(n), Vector6::Zero());
  acc.assign(static_cast<std::size_t>(n), Vector6::Zero());
  vel[0] = base_S_ * v.head<6>();
  acc[0] = base_S_ * a.head<6>();
  for (int i = 1; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeBody& b = tree_.bodies[ui];
    const auto up = static_cast<std::size_t>(b.parent);
    const Vector6 s = jointAxis(b);
    vel[ui] = k.X[ui] * vel[up] + s * v[5 + i];
    acc[ui] = k.X[ui] * acc[up] + s * a[5 + i] + crm(vel[ui]) * s * v[5 + i];
  }
}

ReferenceModel::Vector ReferenceModel::rnea(const Vector& q, const Vector& v, const Vector& a,
                                            bool with_gravity) const {
  const Kinematics k = kinematics(q);
  const int n = numBodies();
  std::vector<Vector6> vel, acc;
  velocities(q, v, a, vel, acc);
  if (with_gravity) {
    // Accelerate the whole tree upwards at g instead of applying gravity to every body.
    Vector6 up = Vector6::Zero();
    up.tail<3>() = k.R[0].transpose() * Eigen::Vector3d(0.0, 0.0, 9.81);
    for (int i = 0; i < n; ++i) {
      acc[static_cast<std::size_t>(i)] += k.X_world[static_cast<std::size_t>(i)] * up;
    }
  }
  std::vector<Vector6> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    f[ui] = inertia_[ui] * acc[ui] + crf(vel[ui]) * inertia_[ui] * vel[ui];
  }
  Vector tau = Vector::Zero(nv());
  for (int i = n - 1; i > 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeBody& b = tree_.bodies[ui];
    tau[5 + i] = jointAxis(b).dot(f[ui]) + b.gear_ratio * b.gear_ratio * b.rotor_inertia * a[5 + i];
    f[static_cast<std::size_t>(b.parent)] += k.X[ui].transpose() * f[ui];
  }
  tau.head<6>() = base_S_.transpose() * f[0];
  return tau;
}

ReferenceModel::Matrix ReferenceModel::massMatrix(const Vector& q) const {
  const Kinematics k = kinematics(q);
  const int n = numBodies();
  std::vector<Matrix6> Ic = inertia_;
  for (int i = n - 1; i > 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    Ic[static_cast<std::size_t>(tree_.bodies[ui].parent)] += k.X[ui].transpose() * Ic[ui] * k.X[ui];
  }
  Matrix H = Matrix::Zero(nv(), nv());
  H.topLeftCorner<6, 6>() = base_S_.transpose() * Ic[0] * base_S_;
  for (int i = 1; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeBody& b = tree_.bodies[ui];
    Vector6 F = Ic[ui] * jointAxis(b);
    H(5 + i, 5 + i) = jointAxis(b).dot(F) + b.gear_ratio * b.gear_ratio * b.rotor_inertia;
    int j = i;
    while (tree_.bodies[static_cast<std::size_t>(j)].parent >= 0) {
      F = k.X[static_cast<std::size_t>(j)].transpose() * F;
      j = tree_.bodies[static_cast<std::size_t>(j)].parent;
      if (j > 0) {
        H(5 + j, 5 + i) = jointAxis(tree_.bodies[static_cast<std::size_t>(j)]).dot(F);
        H(5 + i, 5 + j) = H(5 + j, 5 + i);
      } else {
        H.block(0, 5 + i, 6, 1) = base_S_.transpose() * F;
        H.block(5 + i, 0, 1, 6) = H.block(0, 5 + i, 6, 1).transpose();
      }
    }
  }
  return H;
}

ReferenceModel::Vector ReferenceModel::gravity(const Vector& q) const {
  return rnea(q, Vector::Zero(nv()), Vector::Zero(nv()), true);
}

Eigen::Isometry3d ReferenceModel::bodyPose(const Vector& q, int body) const {
  const Kinematics k = kinematics(q);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = k.R[static_cast<std::size_t>(body)];
  T.translation() = k.p[static_cast<std::size_t>(body)];
  return T;
}

Eigen::Vector3d ReferenceModel::framePosition(const Vector& q, int frame) const {
  const TreeFrame& f = tree_.frames[static_cast<std::size_t>(frame)];
  return bodyPose(q, f.body) * f.position;
}

ReferenceModel::Matrix ReferenceModel::bodyJacobian(const Vector& q, int body) const {
  const Kinematics k = kinematics(q);
  const auto ub = static_cast<std::size_t>(body);
  // Body-coordinate spatial Jacobian: column of joint j is ^bX_j S_j.
  Matrix Jb = Matrix::Zero(6, nv());
  Jb.leftCols<6>() = k.X_world[ub] * base_S_;
  for (int j = 0; j < numJoints(); ++j) {
    if (!tree_.supports(body, j)) continue;
    const auto uj = static_cast<std::size_t>(j + 1);
    // ^bX_j = ^bX_0 (^jX_0)^-1
    const Matrix6 Xbj = k.X_world[ub] * k.X_world[uj].inverse();
    Jb.col(6 + j) = Xbj * jointAxis(tree_.bodies[uj]);
  }
  Matrix J(6, nv());
  J.topRows<3>() = k.R[ub] * Jb.topRows<3>();
  J.bottomRows<3>() = k.R[ub] * Jb.bottomRows<3>();
  return J;
}

ReferenceModel::Vector6 ReferenceModel::bodyVelocity(const Vector& q, const Vector& v, int body) const {
  const Kinematics k = kinematics(q);
  std::vector<Vector6> vel, acc;
  velocities(q, v, Vector::Zero(nv()), vel, acc);
  const auto ub = static_cast<std::size_t>(body);
  Vector6 out;
  out.head<3>() = k.R[ub] * vel[ub].head<3>();
  out.tail<3>() = k.R[ub] * vel[ub].tail<3>();
  return out;
}

ReferenceModel::Vector6 ReferenceModel::bodyJdotQdot(const Vector& q, const Vector& v, int body) const {
  const Kinematics k = kinematics(q);
  std::vector<Vector6> vel, acc;
  velocities(q, v, Vector::Zero(nv()), vel, acc);
  const auto ub = static_cast<std::size_t>(body);
  const Eigen::Vector3d w = vel[ub].head<3>(), vo = vel[ub].tail<3>();
  Vector6 out;
  out.head<3>() = k.R[ub] * acc[ub].head<3>();
  out.tail<3>() = k.R[ub] * (acc[ub].tail<3>() + w.cross(vo));  // spatial -> classical
  return out;
}

ReferenceModel::Matrix ReferenceModel::pointJacobian(const Vector& q, int body, const Eigen::Vector3d& pb) const {
  const Matrix Jb = bodyJacobian(q, body);
  const Eigen::Matrix3d R = bodyPose(q, body).linear();
  const Eigen::Vector3d r = R * pb;
  return Jb.bottomRows<3>() - skew(r) * Jb.topRows<3>();
}

Eigen::Vector3d ReferenceModel::pointJdotQdot(const Vector& q, const Vector& v, int body,
                                              const Eigen::Vector3d& pb) const {
  const Vector6 a = bodyJdotQdot(q, v, body);
  const Vector6 tw = bodyVelocity(q, v, body);
  const Eigen::Vector3d r = bodyPose(q, body).linear() * pb;
  const Eigen::Vector3d w = tw.head<3>();
  return a.tail<3>() + a.head<3>().cross(r) + w.cross(w.cross(r));
}

double ReferenceModel::totalMass() const {
  double m = 0.0;
  for (const TreeBody& b : tree_.bodies) m += b.mass;
  return m;
}

Eigen::Vector3d ReferenceModel::centerOfMass(const Vector& q) const {
  const Kinematics k = kinematics(q);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < tree_.bodies.size(); ++i) c += tree_.bodies[i].mass * (k.p[i] + k.R[i] * tree_.bodies[i].com);
  return c / totalMass();
}

ReferenceModel::Matrix ReferenceModel::centerOfMassJacobian(const Vector& q) const {
  Matrix J = Matrix::Zero(3, nv());
  for (int i = 0; i < numBodies(); ++i) {
    const TreeBody& b = tree_.bodies[static_cast<std::size_t>(i)];
    J += b.mass * pointJacobian(q, i, b.com);
  }
  return J / totalMass();
}

double ReferenceModel::kineticEnergy(const Vector& q, const Vector& v) const {
  std::vector<Vector6> vel, acc;
  velocities(q, v, Vector::Zero(nv()), vel, acc);
  double e = 0.0;
  for (std::size_t i = 0; i < vel.size(); ++i) e += 0.5 * vel[i].dot(inertia_[i] * vel[i]);
  for (int j = 0; j < numJoints(); ++j) {
    const TreeBody& b = tree_.bodies[static_cast<std::size_t>(j + 1)];
    e += 0.5 * b.gear_ratio * b.gear_ratio * b.rotor_inertia * v[6 + j] * v[6 + j];
  }
  return e;
}

ReferenceModel::Matrix ReferenceModel::coriolisMatrix(const Vector& q, const Vector& v) const {
  const Kinematics k = kinematics(q);
  const int n = numBodies();
  const Matrix6 X_base_world = plucker(k.R[0].transpose(), k.p[0]);  // world -> base coordinates
  std::vector<Matrix6> X_to_world(static_cast<std::size_t>(n));       // body -> world coordinates
  for (int i = 0; i < n; ++i) {
    X_to_world[static_cast<std::size_t>(i)] = (k.X_world[static_cast<std::size_t>(i)] * X_base_world).inverse();
  }
  // World-coordinate spatial Jacobian of every body and its time derivative (columns move with their body).
  auto columns = [&](int body, Matrix& J) {
    J.setZero(6, nv());
    J.leftCols<6>() = X_to_world[0] * base_S_;
    for (int j = 0; j < numJoints(); ++j) {
      if (tree_.supports(body, j)) {
        J.col(6 + j) = X_to_world[static_cast<std::size_t>(j + 1)] * jointAxis(tree_.bodies[static_cast<std::size_t>(j + 1)]);
      }
    }
  };
  std::vector<Vector6> vel(static_cast<std::size_t>(n));
  Matrix J;
  for (int i = 0; i < n; ++i) {
    columns(i, J);
    vel[static_cast<std::size_t>(i)] = J * v;
  }
  Matrix C = Matrix::Zero(nv(), nv());
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    columns(i, J);
    Matrix Jdot = Matrix::Zero(6, nv());
    Jdot.leftCols<6>() = crm(vel[0]) * J.leftCols<6>();
    for (int j = 0; j < numJoints(); ++j) {
      if (tree_.supports(i, j)) Jdot.col(6 + j) = crm(vel[static_cast<std::size_t>(j + 1)]) * J.col(6 + j);
    }
    const Matrix6 Xb = X_to_world[ui].inverse();  // world -> body
    const Matrix6 I = Xb.transpose() * inertia_[ui] * Xb;
    const Vector6 h = I * vel[ui];
    Matrix6 hbar = Matrix6::Zero();
    hbar.topLeftCorner<3, 3>() = -skew(h.head<3>());
    hbar.topRightCorner<3, 3>() = -skew(h.tail<3>());
    hbar.bottomLeftCorner<3, 3>() = -skew(h.tail<3>());
    const Matrix6 B = 0.5 * (crf(vel[ui]) * I + hbar - I * crm(vel[ui]));
    C += J.transpose() * (B * J + I * Jdot);
  }
  return C;
}

double ReferenceModel::potentialEnergy(const Vector& q) const { return totalMass() * 9.81 * centerOfMass(q).z(); }

}  // namespace rmpwbc::codegen
