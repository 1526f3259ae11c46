// Whole-body impulsive control (WBIC) QP and inverse dynamics (paper Sec. II-D, after Kim et al.).
//
// The paper's QP over (df, dfr):
//   min  dfr^T Q1 dfr + df^T Q2 df
//   s.t. S_f (A qdd + b + g) = S_f Jc^T fr,   qdd = qdd_cmd + [df; 0],   fr = fr_MPC + dfr,   W fr >= w
// The 6 floating-base equations are solved for df (A_ff, the floating-base block of A, is the SPD composite
// inertia of the whole robot):
//   df = D dfr + c,   D = A_ff^-1 Jc_f^T,   c = A_ff^-1 (Jc_f^T fr_MPC - A_f qdd_cmd - h_f),   h = b + g,
// with A_f the first 6 rows of A and Jc_f the first 6 columns of Jc. What remains is a QP in dfr alone,
//   min 0.5 dfr^T H dfr + g^T dfr,   H = 2 (Q1 + D^T Q2 D),   g = 2 D^T Q2 c,   W dfr >= w - W fr_MPC,
// with 3 nc variables, no equalities and 6 nc inequalities (instead of 6 + 3 nc variables and 6 equalities):
// solved by firmware/qp's dense dual active-set solver. The floating-base equations then hold exactly (to
// rounding) whatever the active set, and the dense solve is a few microseconds.
//
// W per contact, forces in the world frame, flat ground (contact normal = world z):
//   fz >= fz_min,  fz <= fz_max,  mu fz -+ fx >= 0,  mu fz -+ fy >= 0
// (a friction pyramid with mu on each tangential axis, as in the WBIC paper and the lab's code; it admits
// tangential forces up to sqrt(2) mu fz along the diagonals; pass mu / sqrt(2) for the inscribed pyramid).
// The per-contact normal-force bounds are inputs so the gait's transition phases can ramp them.
//
// Inverse dynamics: tau_full = A qdd + h - Jc^T fr, tau = its joint rows; its floating-base rows are the
// residual of the floating-base equations (reported).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "firmware/qp/dense_qp_solver.hpp"

namespace rmpwbc::wbc {

struct ContactForceLimits {
  double mu = 0.7;       // friction coefficient (dimensionless)
  double fz_min = 2.0;   // N, minimum normal force (keeps the contact loaded)
  double fz_max = 150.0; // N, maximum normal force
};

struct WbicWeights {
  double reaction_force = 1.0;  // Q1 = this * I, on dfr (1/N^2)
  double floating_base = 0.1;   // Q2 = this * I, on df (per (m/s^2)^2 and (rad/s^2)^2)
};

enum class WbicStatus { kOk, kNoContact, kQpFailed, kInvalidInput };

constexpr const char* toString(WbicStatus s) {
  switch (s) {
    case WbicStatus::kOk: return "ok";
    case WbicStatus::kNoContact: return "no contact (flight: base acceleration from dynamics)";
    case WbicStatus::kQpFailed: return "QP failed (MPC forces used unchanged)";
    case WbicStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

template <int kNv, int kMaxContacts>
class Wbic {
 public:
  static constexpr int kNumJoints = kNv - 6;
  static constexpr int kMaxForces = 3 * kMaxContacts;
  using MassMatrix = Eigen::Matrix<double, kNv, kNv>;
  using Vector = Eigen::Matrix<double, kNv, 1>;
  using ContactJacobian = Eigen::Matrix<double, Eigen::Dynamic, kNv, Eigen::ColMajor, kMaxForces, kNv>;
  using ForceVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxForces, 1>;
  using Solver = qp::DenseQpSolver<kMaxForces, 0, 2 * kMaxForces>;

  struct Input {
    const MassMatrix* A = nullptr;
    const Vector* nonlinear = nullptr;  // h = b + g
    const Vector* qdd_cmd = nullptr;
    const ContactJacobian* Jc = nullptr;  // 3 nc x nv, contacts stacked
    const ForceVector* fr_mpc = nullptr;  // 3 nc, world frame
    std::array<ContactForceLimits, kMaxContacts> limits{};
    WbicWeights weights{};
  };

  struct Output {
    Vector qdd = Vector::Zero();
    ForceVector fr;
    Eigen::Matrix<double, 6, 1> delta_f = Eigen::Matrix<double, 6, 1>::Zero();
    ForceVector delta_fr;
    Vector tau_full = Vector::Zero();  // A qdd + h - Jc^T fr (floating-base rows: residual, ~0)
    Eigen::Matrix<double, kNumJoints, 1> tau = Eigen::Matrix<double, kNumJoints, 1>::Zero();
    WbicStatus status = WbicStatus::kInvalidInput;
    qp::QpStatus qp_status = qp::QpStatus::kInvalidInput;
    int qp_iterations = 0;
    double floating_base_residual = 0.0;  // |tau_full.head(6)|_inf, N / N m
  };

  explicit Wbic(const qp::QpSettings& settings = {}) : solver_(settings) {}
  // The QP solver's settings (tolerances, iteration cap); no allocation, so also usable between ticks (fault
  // injection: sim_host/experiments/faults/pat_fault_injection.cpp makes every solve fail this way).
  void setQpSettings(const qp::QpSettings& settings) { solver_.setSettings(settings); }
  [[nodiscard]] const qp::QpSettings& qpSettings() const { return solver_.settings(); }

  void solve(const Input& in, Output& out) {
    const MassMatrix& A = *in.A;
    const Vector& h = *in.nonlinear;
    const int nf = static_cast<int>(in.Jc->rows());
    out.fr.setZero(nf);
    out.delta_fr.setZero(nf);
    if (nf % 3 != 0 || nf > kMaxForces || in.fr_mpc->rows() != nf) {
      out.status = WbicStatus::kInvalidInput;
      return;
    }
    const int nc = nf / 3;
    A_ff_llt_.compute(A.template topLeftCorner<6, 6>());
    if (A_ff_llt_.info() != Eigen::Success) {
      out.status = WbicStatus::kInvalidInput;
      return;
    }
    // r0 = Jc_f^T fr_MPC - A_f qdd_cmd - h_f
    Eigen::Matrix<double, 6, 1> r0 = -h.template head<6>();
    r0.noalias() -= A.template topRows<6>() * (*in.qdd_cmd);
    if (nf > 0) r0.noalias() += in.Jc->leftCols(6).transpose() * (*in.fr_mpc);
    const Eigen::Matrix<double, 6, 1> c = A_ff_llt_.solve(r0);

    if (nc == 0) {
      out.delta_f = c;  // flight: the base accelerates as gravity and the joint motion dictate
      out.status = WbicStatus::kNoContact;
      out.qp_status = qp::QpStatus::kOptimal;
      out.qp_iterations = 0;
    } else {
      D_.resize(6, nf);
      D_ = A_ff_llt_.solve(in.Jc->leftCols(6).transpose());
      auto& p = problem_;
      p.num_vars = nf;
      p.num_eq = 0;
      p.num_ineq = 2 * nf;
      const double q1 = in.weights.reaction_force, q2 = in.weights.floating_base;
      p.H.topLeftCorner(nf, nf).noalias() = (2.0 * q2) * D_.transpose() * D_;
      p.H.topLeftCorner(nf, nf).diagonal().array() += 2.0 * q1;
      p.g.head(nf).noalias() = (2.0 * q2) * D_.transpose() * c;
      p.A_in.topLeftCorner(2 * nf, nf).setZero();
      for (int i = 0; i < nc; ++i) {
        const ContactForceLimits& lim = in.limits[static_cast<std::size_t>(i)];
        const int r = 6 * i, k = 3 * i;
        const Eigen::Vector3d f0 = in.fr_mpc->template segment<3>(k);
        // rows: fz >= min; -fz >= -max; mu fz - fx; mu fz + fx; mu fz - fy; mu fz + fy  (all on fr = f0 + dfr)
        const double rows[6][3] = {{0, 0, 1}, {0, 0, -1}, {-1, 0, lim.mu}, {1, 0, lim.mu}, {0, -1, lim.mu},
                                   {0, 1, lim.mu}};
        const double rhs[6] = {lim.fz_min, -lim.fz_max, 0, 0, 0, 0};
        for (int j = 0; j < 6; ++j) {
          const Eigen::Vector3d w(rows[j][0], rows[j][1], rows[j][2]);
          p.A_in.row(r + j).template segment<3>(k) = w.transpose();
          p.b_in(r + j) = rhs[j] - w.dot(f0);
        }
      }
      out.qp_status = solver_.solve(p, x_);
      out.qp_iterations = solver_.info().iterations;
      if (out.qp_status == qp::QpStatus::kOptimal) {
        out.delta_fr = x_.head(nf);
        out.status = WbicStatus::kOk;
      } else {
        out.delta_fr.setZero(nf);  // keep the MPC forces; the floating-base equations still hold via df
        out.status = WbicStatus::kQpFailed;
      }
      out.delta_f = c;
      out.delta_f.noalias() += D_ * out.delta_fr;
      out.fr = *in.fr_mpc + out.delta_fr;
    }
    out.qdd = *in.qdd_cmd;
    out.qdd.template head<6>() += out.delta_f;
    out.tau_full = h;
    out.tau_full.noalias() += A * out.qdd;
    if (nf > 0) out.tau_full.noalias() -= in.Jc->transpose() * out.fr;
    out.tau = out.tau_full.template tail<kNumJoints>();
    out.floating_base_residual = out.tau_full.template head<6>().cwiseAbs().maxCoeff();
  }

  [[nodiscard]] const Solver& solver() const { return solver_; }

 private:
  Solver solver_;
  typename Solver::Problem problem_{};
  typename Solver::VarVector x_ = Solver::VarVector::Zero();
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> A_ff_llt_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxForces> D_;
};

}  // namespace rmpwbc::wbc
