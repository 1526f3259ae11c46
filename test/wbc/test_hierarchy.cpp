// Null-space prioritisation on random SPD mass matrices and random Jacobians (nv = 12, floating base first).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "firmware/wbc/null_space_projection.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc;
using rmpwbc::test::randomMatrix;
using rmpwbc::test::randomSpd;
constexpr int kNv = 12;
using Mat = Eigen::Matrix<double, kNv, kNv>;
using Vec = Eigen::Matrix<double, kNv, 1>;
using Projection = wbc::NullSpaceProjection<kNv, 6>;

struct Level {
  Eigen::Matrix<double, Eigen::Dynamic, kNv, 0, 6, kNv> J;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> target;  // xdd_cmd - Jdot qdot
};

// Contact (nc feet, 3 rows each), body orientation (3), body position (3).
std::array<Level, 3> randomHierarchy(std::mt19937_64& rng, int contact_rows) {
  std::array<Level, 3> levels;
  levels[0].J = randomMatrix<6, kNv>(rng).topRows(contact_rows);
  levels[0].target = randomMatrix<6, 1>(rng).head(contact_rows);  // -Jcdot qdot
  levels[1].J = randomMatrix<3, kNv>(rng);
  levels[1].target = randomMatrix<3, 1>(rng);
  levels[2].J = randomMatrix<3, kNv>(rng);
  levels[2].target = randomMatrix<3, 1>(rng);
  return levels;
}

TEST(NullSpaceProjection, FeasibleHierarchyRealisesEveryLevelExactly) {
  const std::uint64_t seed = 31;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    const int contact_rows = (trial % 2 == 0) ? 3 : 6;  // single and double support
    const Mat A = randomSpd<kNv>(rng);
    const auto levels = randomHierarchy(rng, contact_rows);
    Projection p;
    p.reset(A.inverse());
    Vec qdd = Vec::Zero();
    for (const auto& l : levels) {
      EXPECT_EQ(p.addLevel(l.J), l.J.rows());
      p.apply(l.J, l.target, qdd);
    }
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " trial " << trial);
    // Tolerance scaled by the conditioning of the stacked hierarchy (random square stacks can be ill-conditioned).
    Eigen::Matrix<double, Eigen::Dynamic, kNv, 0, 12, kNv> C(contact_rows + 6, kNv);
    C << levels[0].J, levels[1].J, levels[2].J;
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1> sv =
        Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, kNv, 0, 12, kNv>>(C).singularValues();
    const double cond = sv.maxCoeff() / sv.minCoeff();
    for (const auto& l : levels) {
      ASSERT_LT((l.J * qdd - l.target).norm(), 1e-12 * cond * cond * (1.0 + l.target.norm())) << "cond " << cond;
    }
    // N_k is an A^-1-consistent projector onto the null space of all levels.
    const Mat& N = p.nullSpace();
    ASSERT_LT((N * N - N).norm(), 1e-8 * (1.0 + N.norm()));
    ASSERT_LT((N * A.inverse() - A.inverse() * N.transpose()).norm(), 1e-8 * A.inverse().norm());
    for (const auto& l : levels) ASSERT_LT((l.J * N).norm(), 1e-8 * (1.0 + N.norm()));
    // The contact level alone: qdd_0 = Jc_bar (-Jcdot qdot) is the A-weighted minimum-norm solution.
    Projection c;
    c.reset(A.inverse());
    c.addLevel(levels[0].J);
    Vec qdd0 = Vec::Zero();
    c.apply(levels[0].J, levels[0].target, qdd0);
    const Eigen::MatrixXd Jc = levels[0].J;
    const Eigen::MatrixXd Ai = A.inverse();
    const Eigen::VectorXd qdd0_ref = Ai * Jc.transpose() * (Jc * Ai * Jc.transpose()).inverse() *
                                     Eigen::VectorXd(levels[0].target);
    ASSERT_LT((qdd0 - qdd0_ref).norm(), 1e-8 * (1.0 + qdd0_ref.norm()));
  }
}

TEST(NullSpaceProjection, ConflictingTaskNeverDisturbsHigherPriority) {
  // The body-position task is made to conflict with the contact (two of its rows lie in the contact's row space);
  // the contact and orientation stay exact, the conflicting directions are dropped (rank 1), nothing blows up.
  const std::uint64_t seed = 32;
  std::mt19937_64 rng(seed);
  const Mat A = randomSpd<kNv>(rng);
  auto levels = randomHierarchy(rng, 3);
  levels[2].J.row(0) = levels[0].J.row(0) + 0.5 * levels[0].J.row(1);
  levels[2].J.row(1) = levels[0].J.row(2);
  Projection p;
  p.reset(A.inverse());
  Vec qdd = Vec::Zero();
  int ranks[3];
  for (int i = 0; i < 3; ++i) {
    ranks[i] = p.addLevel(levels[static_cast<std::size_t>(i)].J);
    p.apply(levels[static_cast<std::size_t>(i)].J, levels[static_cast<std::size_t>(i)].target, qdd);
  }
  EXPECT_EQ(ranks[0], 3);
  EXPECT_EQ(ranks[1], 3);
  EXPECT_EQ(ranks[2], 1);
  EXPECT_LT((levels[0].J * qdd - levels[0].target).norm(), 1e-8);
  EXPECT_LT((levels[1].J * qdd - levels[1].target).norm(), 1e-8);
  EXPECT_TRUE(qdd.allFinite());
  EXPECT_LT(qdd.norm(), 1e4);
}

TEST(NullSpaceProjection, IdentityMetricGivesTheOrdinaryPseudoInverseRecursion) {
  const std::uint64_t seed = 33;
  std::mt19937_64 rng(seed);
  const auto levels = randomHierarchy(rng, 3);
  Projection p;
  p.reset(Mat::Identity());
  Vec dq = Vec::Zero();
  p.addLevel(levels[0].J);  // contact: no displacement target, only its null space
  p.addLevel(levels[1].J);
  p.apply(levels[1].J, levels[1].target, dq);
  // Reference: dq = (J1 N0)^+ e1 with N0 = I - Jc^+ Jc (dynamic types, SVD-based pseudo-inverses).
  const Eigen::MatrixXd Jc = levels[0].J, J1 = levels[1].J;
  const Eigen::MatrixXd N0 = Eigen::MatrixXd::Identity(kNv, kNv) - Jc.completeOrthogonalDecomposition().pseudoInverse() * Jc;
  const Eigen::VectorXd dq_ref = (J1 * N0).completeOrthogonalDecomposition().pseudoInverse() *
                                 Eigen::VectorXd(levels[1].target);
  EXPECT_LT((dq - dq_ref).norm(), 1e-9 * (1.0 + dq_ref.norm())) << "seed " << seed;
  EXPECT_LT((Jc * dq).norm(), 1e-10);  // contacts do not move
}

}  // namespace
