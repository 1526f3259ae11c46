// WBIC on random SPD mass matrices and random contact Jacobians: equations of motion, friction cones, forward
// dynamics, and agreement with the un-eliminated QP of the paper (solved with equality constraints).
#include <gtest/gtest.h>

#include <random>

#include "firmware/qp/dense_qp_solver.hpp"
#include "firmware/wbc/wbic.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc;
using rmpwbc::test::randomMatrix;
using rmpwbc::test::randomSpd;
constexpr int kNv = 12;
using WbicT = wbc::Wbic<kNv, 2>;

struct Case {
  WbicT::MassMatrix A;
  WbicT::Vector h, qdd_cmd;
  WbicT::ContactJacobian Jc;
  WbicT::ForceVector fr_mpc;
};

Case randomCase(std::mt19937_64& rng, int nc) {
  Case c;
  c.A = randomSpd<kNv>(rng, 0.5);
  c.h = randomMatrix<kNv, 1>(rng, 5.0);
  c.h(2) += 50.0;  // gravity-like load on the base's z
  c.qdd_cmd = randomMatrix<kNv, 1>(rng, 2.0);
  c.Jc = randomMatrix<6, kNv>(rng).topRows(3 * nc);
  c.fr_mpc.setZero(3 * nc);
  for (int i = 0; i < nc; ++i) c.fr_mpc.segment<3>(3 * i) << 3.0, -2.0, 25.0;
  return c;
}

TEST(Wbic, SatisfiesFloatingBaseDynamicsFrictionAndForwardDynamics) {
  const std::uint64_t seed = 51;
  std::mt19937_64 rng(seed);
  WbicT wbic;
  for (int trial = 0; trial < 200; ++trial) {
    const int nc = 1 + trial % 2;
    const Case c = randomCase(rng, nc);
    WbicT::Input in;
    in.A = &c.A;
    in.nonlinear = &c.h;
    in.qdd_cmd = &c.qdd_cmd;
    in.Jc = &c.Jc;
    in.fr_mpc = &c.fr_mpc;
    for (auto& l : in.limits) l = {0.7, 2.0, 40.0};
    WbicT::Output out;
    wbic.solve(in, out);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial);
    ASSERT_EQ(out.status, wbc::WbicStatus::kOk);
    // Floating-base equations of motion.
    const WbicT::Vector eom = c.A * out.qdd + c.h - c.Jc.transpose() * out.fr;
    ASSERT_LT(eom.head<6>().norm(), 1e-8 * (1.0 + c.h.norm()));
    ASSERT_LT((out.qdd.tail<6>() - c.qdd_cmd.tail<6>()).norm(), 1e-15);  // joints keep the command
    // Friction pyramid and normal-force bounds.
    for (int i = 0; i < nc; ++i) {
      const Eigen::Vector3d f = out.fr.segment<3>(3 * i);
      ASSERT_GE(f.z(), 2.0 - 1e-7);
      ASSERT_LE(f.z(), 40.0 + 1e-7);
      ASSERT_LE(std::abs(f.x()), 0.7 * f.z() + 1e-7);
      ASSERT_LE(std::abs(f.y()), 0.7 * f.z() + 1e-7);
    }
    // Forward dynamics with the torques reproduces the acceleration: A qdd = S^T tau + Jc^T f - h.
    WbicT::Vector rhs = -c.h + c.Jc.transpose() * out.fr;
    rhs.tail<6>() += out.tau;
    const WbicT::Vector qdd_fd = c.A.llt().solve(rhs);
    ASSERT_LT((qdd_fd - out.qdd).norm(), 1e-7 * (1.0 + out.qdd.norm()));
  }
}

TEST(Wbic, EqualsTheUneliminatedQpWithEqualityConstraints) {
  const std::uint64_t seed = 52;
  std::mt19937_64 rng(seed);
  WbicT wbic;
  for (int trial = 0; trial < 100; ++trial) {
    const int nc = 1 + trial % 2, nf = 3 * nc;
    const Case c = randomCase(rng, nc);
    WbicT::Input in;
    in.A = &c.A;
    in.nonlinear = &c.h;
    in.qdd_cmd = &c.qdd_cmd;
    in.Jc = &c.Jc;
    in.fr_mpc = &c.fr_mpc;
    in.weights = {1.0, 0.1};
    for (auto& l : in.limits) l = {0.6, 5.0, 30.0};
    WbicT::Output out;
    wbic.solve(in, out);
    ASSERT_EQ(out.status, wbc::WbicStatus::kOk);
    // Variables x = [df (6); dfr (nf)]: min dfr' Q1 dfr + df' Q2 df,  A_ff df - Jc_f' dfr = Jc_f' f0 - A_f qdd - h_f.
    qp::DenseQpSolver<12, 6, 12> full;
    qp::QpProblem<12, 6, 12> p;
    p.num_vars = 6 + nf;
    p.num_eq = 6;
    p.num_ineq = 2 * nf;
    p.H.setZero();
    p.H.topLeftCorner(6, 6).diagonal().setConstant(2.0 * 0.1);
    p.H.block(6, 6, nf, nf).diagonal().setConstant(2.0 * 1.0);
    p.A_eq.topLeftCorner(6, 6) = c.A.topLeftCorner<6, 6>();
    p.A_eq.block(0, 6, 6, nf) = -c.Jc.leftCols(6).transpose();
    p.b_eq = c.Jc.leftCols(6).transpose() * c.fr_mpc - c.A.topRows<6>() * c.qdd_cmd - c.h.head<6>();
    for (int i = 0; i < nc; ++i) {
      const Eigen::Vector3d f0 = c.fr_mpc.segment<3>(3 * i);
      const Eigen::Vector3d w[6] = {{0, 0, 1}, {0, 0, -1}, {-1, 0, 0.6}, {1, 0, 0.6}, {0, -1, 0.6}, {0, 1, 0.6}};
      const double b[6] = {5.0, -30.0, 0, 0, 0, 0};
      for (int j = 0; j < 6; ++j) {
        p.A_in.block<1, 3>(6 * i + j, 6 + 3 * i) = w[j].transpose();
        p.b_in(6 * i + j) = b[j] - w[j].dot(f0);
      }
    }
    Eigen::Matrix<double, 12, 1> x;
    ASSERT_EQ(full.solve(p, x), qp::QpStatus::kOptimal);
    EXPECT_LT((x.head<6>() - out.delta_f).norm(), 1e-6 * (1.0 + x.norm())) << "seed " << seed << " " << trial;
    EXPECT_LT((x.segment(6, nf) - out.delta_fr).norm(), 1e-6 * (1.0 + x.norm()));
  }
}

TEST(Wbic, FlightAndInfeasibleBoundsAreReportedAndStayConsistent) {
  std::mt19937_64 rng(53);
  WbicT wbic;
  Case c = randomCase(rng, 0);
  WbicT::Input in;
  in.A = &c.A;
  in.nonlinear = &c.h;
  in.qdd_cmd = &c.qdd_cmd;
  in.Jc = &c.Jc;
  in.fr_mpc = &c.fr_mpc;
  WbicT::Output out;
  wbic.solve(in, out);
  EXPECT_EQ(out.status, wbc::WbicStatus::kNoContact);
  EXPECT_LT(out.floating_base_residual, 1e-9);
  // Ramp bounds that cross (min > max): the QP is infeasible, the MPC forces are kept, dynamics still consistent.
  c = randomCase(rng, 1);
  in.Jc = &c.Jc;
  in.fr_mpc = &c.fr_mpc;
  in.limits[0] = {0.7, 50.0, 10.0};
  wbic.solve(in, out);
  EXPECT_EQ(out.status, wbc::WbicStatus::kQpFailed);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_LT(out.floating_base_residual, 1e-8 * (1.0 + c.h.norm()));
}

}  // namespace
