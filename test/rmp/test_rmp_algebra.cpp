// RMP algebra: pullback, composition through a tree, resolve, and the attractor RMP, on plain random matrices.
#include <gtest/gtest.h>

#include <random>

#include "firmware/rmp/attractor_rmp.hpp"
#include "firmware/rmp/rmp.hpp"
#include "firmware/rmp/symmetric_pseudo_inverse.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc::rmp;
using rmpwbc::test::randomMatrix;
using rmpwbc::test::randomPsd;
using rmpwbc::test::randomSpd;
constexpr int kNv = 12;

TEST(RmpAlgebra, PullbackIsTheNaturalFormSumOverChildren) {
  const std::uint64_t seed = 1;
  std::mt19937_64 rng(seed);
  NaturalRmp<3> c1;
  c1.f = randomMatrix<3, 1>(rng);
  c1.M = randomSpd<3>(rng);
  NaturalRmp<1> c2;
  c2.f(0) = 0.7;
  c2.M(0, 0) = 2.0;
  const auto J1 = randomMatrix<3, kNv>(rng);
  const auto J2 = randomMatrix<1, kNv>(rng);
  const auto h1 = randomMatrix<3, 1>(rng);
  const auto h2 = randomMatrix<1, 1>(rng);
  NaturalRmp<kNv> root;
  pullbackAdd(c1, J1, h1, root);
  pullbackAdd(c2, J2, h2, root);
  const Eigen::Matrix<double, kNv, 1> f_expected =
      J1.transpose() * (c1.f - c1.M * h1) + J2.transpose() * (c2.f - c2.M * h2);
  const Eigen::Matrix<double, kNv, kNv> M_expected = J1.transpose() * c1.M * J1 + J2.transpose() * c2.M * J2;
  EXPECT_LT((root.f - f_expected).norm(), 1e-12) << "seed " << seed;
  EXPECT_LT((root.M - M_expected).norm(), 1e-12);
  EXPECT_LT((root.M - root.M.transpose()).norm(), 1e-12);
}

TEST(RmpAlgebra, ThreeLevelTreeEqualsTheFlattenedChainRule) {
  const std::uint64_t seed = 2;
  std::mt19937_64 rng(seed);
  // root (6) --J1--> middle (4) --J2--> leaf (2)
  const auto J1 = randomMatrix<4, 6>(rng);
  const auto J2 = randomMatrix<2, 4>(rng);
  const auto jd1_xd = randomMatrix<4, 1>(rng);  // Jdot1 * xdot_root
  const Eigen::Matrix<double, 6, 1> xd_root = randomMatrix<6, 1>(rng);
  Eigen::Matrix<double, 4, 1> xd_mid;
  pushforward(J1, xd_root, xd_mid);
  EXPECT_LT((xd_mid - J1 * xd_root).norm(), 1e-15);
  const auto jd2_xd = randomMatrix<2, 1>(rng);  // Jdot2 * xdot_mid
  NaturalRmp<2> leaf;
  leaf.f = randomMatrix<2, 1>(rng);
  leaf.M = randomSpd<2>(rng);
  NaturalRmp<4> mid;
  pullbackAdd(leaf, J2, jd2_xd, mid);
  NaturalRmp<6> root;
  pullbackAdd(mid, J1, jd1_xd, root);
  // Flattened: J = J2 J1, Jdot xdot = J2 (Jdot1 xd_root) + Jdot2 xd_mid.
  const Eigen::Matrix<double, 2, 6> J = J2 * J1;
  const Eigen::Matrix<double, 2, 1> h = J2 * jd1_xd + jd2_xd;
  NaturalRmp<6> flat;
  pullbackAdd(leaf, J, h, flat);
  EXPECT_LT((root.f - flat.f).norm(), 1e-12) << "seed " << seed;
  EXPECT_LT((root.M - flat.M).norm(), 1e-12);
}

TEST(RmpAlgebra, ResolveIsTheMoorePenroseSolution) {
  const std::uint64_t seed = 3;
  std::mt19937_64 rng(seed);
  NaturalRmp<kNv> rmp;
  rmp.M = randomSpd<kNv>(rng);
  rmp.f = randomMatrix<kNv, 1>(rng);
  Eigen::Matrix<double, kNv, 1> a;
  EXPECT_EQ(resolve(rmp, a), kNv);
  EXPECT_LT((rmp.M * a - rmp.f).norm(), 1e-10) << "seed " << seed;
  // Rank-deficient metric: a is the minimum-norm least-squares solution (in the range of M).
  rmp.M = randomPsd<kNv, 4>(rng);
  EXPECT_EQ(resolve(rmp, a), 4);
  const Eigen::MatrixXd Md = rmp.M;
  const Eigen::VectorXd a_ref = Md.completeOrthogonalDecomposition().solve(Eigen::VectorXd(rmp.f));
  EXPECT_LT((a - a_ref).norm(), 1e-8 * (1.0 + a_ref.norm()));
}

TEST(RmpAlgebra, PseudoInverseSatisfiesThePenroseConditionsAndTruncates) {
  const std::uint64_t seed = 4;
  std::mt19937_64 rng(seed);
  const auto S = randomPsd<6, 3>(rng);
  Eigen::Matrix<double, 6, 6> P;
  EXPECT_EQ(symmetricPseudoInverse(S, P), 3);
  EXPECT_LT((S * P * S - S).norm(), 1e-10 * S.norm());
  EXPECT_LT((P * S * P - P).norm(), 1e-10 * P.norm());
  EXPECT_LT((S * P - (S * P).transpose()).norm(), 1e-10);
  // Fixed-maximum dynamic sizes work the same way.
  using Dyn = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  Dyn Sd = S.topLeftCorner(4, 4), Pd;
  const int rank = symmetricPseudoInverse(Sd, Pd);
  EXPECT_EQ(Pd.rows(), 4);
  EXPECT_LT((Sd * Pd * Sd - Sd).norm(), 1e-9 * Sd.norm()) << rank;
  // The zero matrix has rank 0 and pseudo-inverse 0.
  EXPECT_EQ(symmetricPseudoInverse(Eigen::Matrix<double, 6, 6>::Zero().eval(), P), 0);
  EXPECT_EQ(P.norm(), 0.0);
}

TEST(AttractorRmp, PolicyIsPdWithFeedForwardAndMetricIsOperationalSpaceInertia) {
  const std::uint64_t seed = 5;
  std::mt19937_64 rng(seed);
  const auto A = randomSpd<kNv>(rng);
  const Eigen::Matrix<double, kNv, kNv> A_inv = A.inverse();
  const auto J = randomMatrix<3, kNv>(rng);
  AttractorRmpParams<3> params;
  params.kp << 300, 200, 100;
  params.kd << 15, 10, 5;
  AttractorReference<3> ref;
  ref.x = randomMatrix<3, 1>(rng);
  ref.xd = randomMatrix<3, 1>(rng);
  ref.xdd = randomMatrix<3, 1>(rng);
  const Eigen::Vector3d x = randomMatrix<3, 1>(rng);
  const Eigen::Vector3d xd = randomMatrix<3, 1>(rng);
  NaturalRmp<3> rmp;
  Eigen::Vector3d a;
  EXPECT_EQ(evaluateAttractorRmp(x, xd, ref, params, J, A_inv, rmp, a), 3);
  const Eigen::Vector3d a_expected = ref.xdd + params.kp.cwiseProduct(ref.x - x) + params.kd.cwiseProduct(ref.xd - xd);
  EXPECT_LT((a - a_expected).norm(), 1e-12) << "seed " << seed;
  const Eigen::Matrix3d Lambda = (J * A.inverse() * J.transpose()).inverse();
  EXPECT_LT((rmp.M - Lambda).norm(), 1e-9 * Lambda.norm());
  EXPECT_LT((rmp.f - Lambda * a).norm(), 1e-9 * (Lambda * a).norm());
  // A lone attractor pulled back and resolved at the root realises its acceleration: J qdd + Jdot qdot = a.
  const auto h = randomMatrix<3, 1>(rng);
  NaturalRmp<kNv> root;
  pullbackAdd(rmp, J, h, root);
  Eigen::Matrix<double, kNv, 1> qdd;
  EXPECT_EQ(resolve(root, qdd), 3);
  EXPECT_LT((J * qdd + h - a).norm(), 1e-7 * a.norm());
}

}  // namespace
