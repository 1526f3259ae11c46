// The projected root pullback against an independent dense KKT solve of the paper's constrained weighted
// least-squares problem, and the invariance of the higher-priority tasks under arbitrary RMPs.
#include <gtest/gtest.h>

#include <random>

#include "firmware/rmp/rmp.hpp"
#include "firmware/wbc/null_space_projection.hpp"
#include "firmware/wbc/projected_rmp_pullback.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc;
using rmpwbc::test::randomMatrix;
using rmpwbc::test::randomSpd;
constexpr int kNv = 12;
using Mat = Eigen::Matrix<double, kNv, kNv>;
using Vec = Eigen::Matrix<double, kNv, 1>;

struct Problem {
  Mat A;
  Eigen::MatrixXd C;  // stacked higher-priority Jacobians (contact, orientation, position)
  Eigen::VectorXd d;  // their targets (xdd_cmd - Jdot qdot)
  // RMP leaves: attractor (3-D) and two collision pairs (1-D).
  Eigen::Matrix<double, 3, kNv> Ja;
  Eigen::Vector3d ha, xdd_a;
  Eigen::Matrix3d Ma;
  Eigen::Matrix<double, 1, kNv> Jc1, Jc2;
  double h1, h2, x1, x2, m1, m2;
};

Problem randomProblem(std::mt19937_64& rng, int contact_rows) {
  Problem p;
  p.A = randomSpd<kNv>(rng);
  p.C = Eigen::MatrixXd(randomMatrix<12, kNv>(rng)).topRows(contact_rows + 6);
  p.d = Eigen::VectorXd(randomMatrix<12, 1>(rng)).head(contact_rows + 6);
  p.Ja = randomMatrix<3, kNv>(rng);
  p.ha = randomMatrix<3, 1>(rng);
  p.xdd_a = randomMatrix<3, 1>(rng);
  p.Ma = randomSpd<3>(rng);
  p.Jc1 = randomMatrix<1, kNv>(rng);
  p.Jc2 = randomMatrix<1, kNv>(rng);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  p.h1 = u(rng); p.h2 = u(rng); p.x1 = u(rng); p.x2 = u(rng); p.m1 = u(rng); p.m2 = u(rng);
  return p;
}

// The firmware path: hierarchy (contact, orientation, position), RMP tree pullback, projected pullback.
Vec firmwareSolve(const Problem& p, int contact_rows, Vec* qdd_k_out = nullptr, Mat* N_out = nullptr) {
  wbc::NullSpaceProjection<kNv, 6> proj;
  proj.reset(p.A.inverse());
  Vec qdd_k = Vec::Zero();
  const int sizes[3] = {contact_rows, 3, 3};
  int row = 0;
  for (int s : sizes) {
    const Eigen::Matrix<double, Eigen::Dynamic, kNv, 0, 6, kNv> J = p.C.middleRows(row, s);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> t = p.d.segment(row, s);
    proj.addLevel(J);
    proj.apply(J, t, qdd_k);
    row += s;
  }
  rmp::NaturalRmp<kNv> root;
  rmp::NaturalRmp<3> attractor;
  attractor.M = p.Ma;
  attractor.f = p.Ma * p.xdd_a;
  rmp::pullbackAdd(attractor, p.Ja, p.ha, root);
  rmp::NaturalRmp<1> c1, c2;
  c1.M(0, 0) = p.m1; c1.f(0) = p.m1 * p.x1;
  c2.M(0, 0) = p.m2; c2.f(0) = p.m2 * p.x2;
  rmp::pullbackAdd(c1, p.Jc1, Eigen::Matrix<double, 1, 1>(p.h1), root);
  rmp::pullbackAdd(c2, p.Jc2, Eigen::Matrix<double, 1, 1>(p.h2), root);
  Vec qdd;
  wbc::projectedRmpPullback<kNv>(qdd_k, proj.nullSpace(), root, {}, qdd);
  if (qdd_k_out) *qdd_k_out = qdd_k;
  if (N_out) *N_out = proj.nullSpace();
  return qdd;
}

// Independent: min sum_i ||J_i qdd + h_i - xdd_i||^2_{M_i}  s.t.  C qdd = d, as one dense KKT system.
Eigen::VectorXd kktSolve(const Problem& p) {
  const int n = kNv, m = static_cast<int>(p.C.rows());
  Eigen::MatrixXd J(5, n);
  J << p.Ja, p.Jc1, p.Jc2;
  Eigen::VectorXd b(5);
  b << p.xdd_a - p.ha, p.x1 - p.h1, p.x2 - p.h2;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(5, 5);
  W.topLeftCorner(3, 3) = p.Ma;
  W(3, 3) = p.m1;
  W(4, 4) = p.m2;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = J.transpose() * W * J;
  K.topRightCorner(n, m) = p.C.transpose();
  K.bottomLeftCorner(m, n) = p.C;
  Eigen::VectorXd rhs(n + m);
  rhs << J.transpose() * W * b, p.d;
  return K.fullPivLu().solve(rhs).head(n);
}

TEST(ProjectedRmpPullback, EqualsTheConstrainedWeightedLeastSquaresSolution) {
  const std::uint64_t seed = 41;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    // Single support (3 contact rows): 12 - 9 = 3 free directions, steered by the RMPs (metric rank 5).
    const auto p = randomProblem(rng, 3);
    const Vec qdd = firmwareSolve(p, 3);
    const Eigen::VectorXd ref = kktSolve(p);
    ASSERT_LT((qdd - ref).norm(), 1e-7 * (1.0 + ref.norm())) << "seed " << seed << " trial " << trial;
    ASSERT_LT((p.C * qdd - p.d).norm(), 1e-8 * (1.0 + p.d.norm()));
  }
}

TEST(ProjectedRmpPullback, HigherPriorityTasksAreUnaffectedByAnythingTheRmpsAsk) {
  const std::uint64_t seed = 42;
  std::mt19937_64 rng(seed);
  for (int contact_rows : {3, 6}) {
    auto p = randomProblem(rng, contact_rows);
    Vec qdd_k;
    Mat N;
    const Vec qdd_a = firmwareSolve(p, contact_rows, &qdd_k, &N);
    for (int k = 0; k < 20; ++k) {
      // Perturb every RMP: policies, metrics, Jacobians, curvature terms.
      auto q = p;
      q.Ja = randomMatrix<3, kNv>(rng);
      q.xdd_a = randomMatrix<3, 1>(rng, 100.0);
      q.Ma = randomSpd<3>(rng);
      q.Jc1 = randomMatrix<1, kNv>(rng);
      q.x1 = 50.0 * k;
      q.m1 = 1e3;
      const Vec qdd_b = firmwareSolve(q, contact_rows);
      ASSERT_LT((p.C * qdd_b - p.d).norm(), 1e-8 * (1.0 + p.d.norm() + qdd_b.norm())) << "seed " << seed;
      // The difference lies wholly in the null space of the hierarchy.
      ASSERT_LT((p.C * (qdd_b - qdd_a)).norm(), 1e-8 * (1.0 + (qdd_b - qdd_a).norm()));
      ASSERT_LT(((qdd_b - qdd_k) - N * (qdd_b - qdd_k)).norm(), 1e-8 * (1.0 + qdd_b.norm()));
    }
    if (contact_rows == 6) {
      // Double support with orientation and position: no freedom is left, the RMPs change nothing.
      EXPECT_LT((qdd_a - qdd_k).norm(), 1e-8 * (1.0 + qdd_k.norm()));
    }
  }
}

TEST(ProjectedRmpPullback, ZeroRmpLeavesTheHierarchyCommand) {
  std::mt19937_64 rng(43);
  const Vec qdd_k = randomMatrix<kNv, 1>(rng);
  const Mat N = Mat::Identity();
  rmp::NaturalRmp<kNv> root;
  Vec qdd;
  const auto r = wbc::projectedRmpPullback<kNv>(qdd_k, N, root, {}, qdd);
  EXPECT_EQ(r.rank, 0);
  EXPECT_EQ((qdd - qdd_k).norm(), 0.0);
}

}  // namespace
