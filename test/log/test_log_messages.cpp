// The log's message builders: the transform tree composes back to the bodies' world poses (checked with Eigen,
// an independent quaternion implementation), the capsule primitive's cylinder spans the segment, times split
// into seconds and nanoseconds.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "firmware/log/log_messages.hpp"

namespace rmpwbc::log {
namespace {

Eigen::Quaterniond q(const Json& j) { return {j["w"].get<double>(), j["x"].get<double>(), j["y"].get<double>(), j["z"].get<double>()}; }
Eigen::Vector3d v(const Json& j) { return {j["x"].get<double>(), j["y"].get<double>(), j["z"].get<double>()}; }

TEST(LogMessages, TransformTreeComposesToTheWorldPoses) {
  const std::uint64_t seed = 17;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<const char*, 4> names{"base", "a", "b", "c"};
  std::array<int, 4> parents{-1, 0, 1, 0};
  std::array<std::array<double, 3>, 4> p{};
  std::array<std::array<double, 4>, 4> r{};
  std::array<Eigen::Quaterniond, 4> world;
  for (int i = 0; i < 4; ++i) {
    // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for a call's arguments
    // (last first) and in a braced list's order (left to right).
    const double qz = u(rng);
    const double qy = u(rng);
    const double qx = u(rng);
    const double qw = u(rng);
    world[i] = Eigen::Quaterniond(qw, qx, qy, qz).normalized();
    for (double& c : p[i]) c = u(rng);
    r[i] = {world[i].x(), world[i].y(), world[i].z(), world[i].w()};
  }
  const Json m = linkTransformsJson(1500000000, {names, parents, p, r});
  ASSERT_EQ(m["transforms"].size(), 4u);
  EXPECT_EQ(m["transforms"][0]["parent_frame_id"], "world");
  EXPECT_EQ(m["transforms"][0]["timestamp"]["sec"], 1);
  EXPECT_EQ(m["transforms"][0]["timestamp"]["nsec"], 500000000);
  for (int i = 1; i < 4; ++i) {
    const Json& t = m["transforms"][static_cast<std::size_t>(i)];
    EXPECT_EQ(t["parent_frame_id"], names[static_cast<std::size_t>(parents[i])]);
    EXPECT_EQ(t["child_frame_id"], names[static_cast<std::size_t>(i)]);
    const int pa = parents[i];
    const Eigen::Vector3d pw = Eigen::Vector3d(p[pa].data()) + world[pa] * v(t["translation"]);
    const Eigen::Quaterniond qw = world[pa] * q(t["rotation"]);
    EXPECT_LT((pw - Eigen::Vector3d(p[i].data())).norm(), 1e-12) << "seed " << seed << " body " << i;
    EXPECT_LT(qw.angularDistance(world[i]), 1e-9) << "seed " << seed << " body " << i;
  }
}

TEST(LogMessages, CapsuleCylinderSpansTheSegment) {
  Json e = sceneEntityJson(0, "world", "x");
  const std::array<double, 3> a{0.1, -0.2, 0.3}, b{-0.2, 0.4, 0.1};
  appendCapsule(e, a, b, 0.02, Rgba{});
  ASSERT_EQ(e["cylinders"].size(), 1u);
  ASSERT_EQ(e["spheres"].size(), 2u);
  const Json& c = e["cylinders"][0];
  const Eigen::Vector3d mid = v(c["pose"]["position"]);
  const Eigen::Vector3d axis = q(c["pose"]["orientation"]) * Eigen::Vector3d::UnitZ();
  const double length = c["size"]["z"].get<double>();
  // Foxglove's cylinder: centred at the pose, along its z axis, size.z long.
  EXPECT_LT((mid + 0.5 * length * axis - Eigen::Vector3d(b.data())).norm(), 1e-12);
  EXPECT_LT((mid - 0.5 * length * axis - Eigen::Vector3d(a.data())).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(c["size"]["x"].get<double>(), 0.04);
}

TEST(LogMessages, ArrowPointsAlongTheForce) {
  Json e = sceneEntityJson(0, "world", "x");
  appendArrow(e, {0, 0, 0}, {0, -0.3, 0}, 0.01, Rgba{});
  const Json& a = e["arrows"][0];
  const Eigen::Vector3d dir = q(a["pose"]["orientation"]) * Eigen::Vector3d::UnitX();
  EXPECT_LT((dir - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_NEAR(a["shaft_length"].get<double>() + a["head_length"].get<double>(), 0.3, 1e-12);
  // Opposite to the reference axis: the half-turn branch.
  Json e2 = sceneEntityJson(0, "world", "y");
  appendArrow(e2, {0, 0, 0}, {-2, 0, 0}, 0.01, Rgba{});
  EXPECT_LT((q(e2["arrows"][0]["pose"]["orientation"]) * Eigen::Vector3d::UnitX() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
}

}  // namespace
}  // namespace rmpwbc::log
