// The capsule-distance task map: Jacobian against finite differences, Jdot*qdot against a second difference.
#include <gtest/gtest.h>

#include <random>

#include "firmware/geometry/capsule_distance.hpp"
#include "firmware/rmp/distance_task_map.hpp"
#include "test/rmp/random_matrices.hpp"

namespace {

using namespace rmpwbc;
using rmpwbc::test::randomMatrix;
constexpr int kNv = 12;
using Vec = Eigen::Matrix<double, kNv, 1>;
using PointJ = Eigen::Matrix<double, 3, kNv>;

// Capsule end points that depend affinely on q: p_k(q) = c_k + G_k q. A "rigidly translating" capsule uses the
// same G for both ends.
struct AffineCapsules {
  Eigen::Vector3d c[4];
  PointJ G[4];
  double ra = 0.015, rb = 0.015;
  geometry::CapsuleDistance distance(const Vec& q) const {
    const geometry::Capsule a{c[0] + G[0] * q, c[1] + G[1] * q, ra};
    const geometry::Capsule b{c[2] + G[2] * q, c[3] + G[3] * q, rb};
    return geometry::capsuleDistance(a, b);
  }
  // Jacobians of the body-fixed points at the witness parameters (linear interpolation of the end points).
  void witnessJacobians(const geometry::CapsuleDistance& cd, PointJ& Ja, PointJ& Jb) const {
    Ja = (1.0 - cd.s) * G[0] + cd.s * G[1];
    Jb = (1.0 - cd.t) * G[2] + cd.t * G[3];
  }
};

AffineCapsules randomCapsules(std::mt19937_64& rng, bool translating) {
  AffineCapsules ac;
  ac.c[0] = Eigen::Vector3d(0.0, 0.05, 0.0) + randomMatrix<3, 1>(rng, 0.02);
  ac.c[1] = Eigen::Vector3d(0.0, 0.05, -0.2) + randomMatrix<3, 1>(rng, 0.02);
  ac.c[2] = Eigen::Vector3d(0.03, -0.05, 0.0) + randomMatrix<3, 1>(rng, 0.02);
  ac.c[3] = Eigen::Vector3d(-0.03, -0.05, -0.2) + randomMatrix<3, 1>(rng, 0.02);
  for (auto& g : ac.G) g = randomMatrix<3, kNv>(rng, 0.05);
  if (translating) {
    ac.G[1] = ac.G[0];
    ac.G[3] = ac.G[2];
  }
  return ac;
}

TEST(DistanceTaskMap, JacobianMatchesCentralFiniteDifferences) {
  const std::uint64_t seed = 21;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const auto ac = randomCapsules(rng, false);
    const Vec q = randomMatrix<kNv, 1>(rng, 0.1);
    const Vec qd = randomMatrix<kNv, 1>(rng, 1.0);
    const auto cd = ac.distance(q);
    PointJ Ja, Jb;
    ac.witnessJacobians(cd, Ja, Jb);
    rmp::DistanceTaskState<kNv> task;
    rmp::evaluateDistanceTaskMap<kNv>(cd, Ja, Jb, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), qd, true, task);
    EXPECT_NEAR(task.x, cd.distance, 1e-15);
    const double h = 1e-6;
    Eigen::Matrix<double, 1, kNv> J_fd;
    for (int i = 0; i < kNv; ++i) {
      Vec dq = Vec::Zero();
      dq(i) = h;
      J_fd(i) = (ac.distance(q + dq).distance - ac.distance(q - dq).distance) / (2.0 * h);
    }
    ASSERT_LT((task.J - J_fd).norm(), 1e-6 * (1.0 + J_fd.norm())) << "seed " << seed << " trial " << trial;
    ASSERT_NEAR(task.xd, J_fd.dot(qd), 1e-6 * (1.0 + std::abs(task.xd)));
  }
}

TEST(DistanceTaskMap, JdotQdotIncludesTheNormalRotationTerm) {
  // Rigidly translating capsules: the witness points' material accelerations are zero, so the whole second
  // derivative of the distance along q(t) = q + t qd is the normal-rotation term. The random capsules cover
  // crossing interiors (term zero), end point against interior, and end point against end point.
  const std::uint64_t seed = 22;
  std::mt19937_64 rng(seed);
  int nonzero = 0;
  for (int trial = 0; trial < 400; ++trial) {
    auto ac = randomCapsules(rng, true);
    if (trial % 2 == 1) {  // pull B down so that end points are often the witnesses
      ac.c[2].z() -= 0.15;
      ac.c[3].z() -= 0.15;
    }
    const Vec q = randomMatrix<kNv, 1>(rng, 0.1);
    const Vec qd = randomMatrix<kNv, 1>(rng, 1.0);
    const auto cd = ac.distance(q);
    PointJ Ja, Jb;
    ac.witnessJacobians(cd, Ja, Jb);
    rmp::DistanceTaskState<kNv> with, without;
    rmp::evaluateDistanceTaskMap<kNv>(cd, Ja, Jb, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), qd, true, with);
    rmp::evaluateDistanceTaskMap<kNv>(cd, Ja, Jb, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), qd, false,
                                      without);
    const double h = 1e-4;
    const double xdd_fd =
        (ac.distance(q + h * qd).distance - 2.0 * cd.distance + ac.distance(q - h * qd).distance) / (h * h);
    ASSERT_NEAR(with.jdot_qdot, xdd_fd, 1e-4 * (1.0 + std::abs(xdd_fd))) << "seed " << seed << " trial " << trial;
    ASSERT_EQ(without.jdot_qdot, 0.0);
    ASSERT_GE(with.jdot_qdot, 0.0);
    if (with.jdot_qdot > 1e-3) ++nonzero;
  }
  EXPECT_GT(nonzero, 50);
}

TEST(DistanceTaskMap, AddsTheWitnessPointAccelerationsAlongTheNormal) {
  geometry::CapsuleDistance cd;
  cd.normal = Eigen::Vector3d::UnitY();
  cd.segment_distance = 0.1;
  const PointJ Z = PointJ::Zero();
  rmp::DistanceTaskState<kNv> task;
  rmp::evaluateDistanceTaskMap<kNv>(cd, Z, Z, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6), Vec::Zero(), true,
                                    task);
  EXPECT_NEAR(task.jdot_qdot, 2.0 - 5.0, 1e-15);
}

}  // namespace
