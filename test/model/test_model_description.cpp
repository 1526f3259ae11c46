// The generated description table (model::RobotDescription) and constants: consistent with the URDF.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstring>

#include "test/model/model_test_support.hpp"

namespace rmpwbc::test {
namespace {

template <class Robot>
class modelDescription : public ::testing::Test {};
TYPED_TEST_SUITE(modelDescription, Robots, RobotNames);

// Sums every <mass value> in the URDF directly, independently of the parser's merging of fixed links.
double urdfMassSum(const char* path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path), tinyxml2::XML_SUCCESS);
  double sum = 0.0;
  for (auto* l = doc.FirstChildElement("robot")->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    if (auto* in = l->FirstChildElement("inertial")) sum += in->FirstChildElement("mass")->DoubleAttribute("value");
  }
  return sum;
}

TYPED_TEST(modelDescription, TotalMassIsTheUrdfSum) {
  using Robot = TypeParam;
  const double urdf = urdfMassSum(RobotUnderTest<Robot>::kUrdf);
  EXPECT_NEAR(Robot::kTotalMass, urdf, 1e-12);
  EXPECT_NEAR(Robot::kDescription.total_mass, urdf, 1e-12);
  double bodies = 0.0;
  for (const auto& b : Robot::kDescription.bodies) bodies += b.mass;
  EXPECT_NEAR(bodies, urdf, 1e-12);
}

TYPED_TEST(modelDescription, TableMatchesParsedTree) {
  using Robot = TypeParam;
  const auto& tree = referenceModel<Robot>().tree();
  ASSERT_EQ(static_cast<int>(tree.bodies.size()), Robot::kNumBodies);
  ASSERT_EQ(static_cast<int>(tree.frames.size()), Robot::kNumFrames);
  ASSERT_EQ(static_cast<int>(tree.capsules.size()), Robot::kNumCapsules);
  ASSERT_EQ(Robot::kNq, 7 + Robot::kNumJoints);
  ASSERT_EQ(Robot::kNv, 6 + Robot::kNumJoints);
  for (int b = 0; b < Robot::kNumBodies; ++b) {
    const auto& d = Robot::kDescription.bodies[static_cast<std::size_t>(b)];
    const auto& t = tree.bodies[static_cast<std::size_t>(b)];
    EXPECT_STREQ(d.name, t.name.c_str());
    EXPECT_EQ(d.parent, t.parent);
    EXPECT_EQ(d.parent, Robot::kParents[static_cast<std::size_t>(b)]);
    EXPECT_DOUBLE_EQ(d.mass, t.mass);
    EXPECT_DOUBLE_EQ(d.gear_ratio, b == 0 ? 0.0 : t.gear_ratio);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(d.axis[static_cast<std::size_t>(k)], b == 0 ? (k == 0 ? 1.0 : 0.0) : t.axis[k]);
  }
  for (int k = 0; k < Robot::kNumFeet; ++k) {
    const int f = Robot::kFootFrames[static_cast<std::size_t>(k)];
    EXPECT_EQ(Robot::kDescription.foot_frames[static_cast<std::size_t>(k)], f);
    EXPECT_EQ(Robot::kFootBodies[static_cast<std::size_t>(k)], Robot::kDescription.frames[static_cast<std::size_t>(f)].body);
  }
}

TEST(modelDescriptionPat, DataSheetFacts) {
  using robots::Pat;
  static_assert(Pat::kNumJoints == 6 && Pat::kNumFeet == 2 && Pat::kNumCapsules == 4);
  EXPECT_NEAR(Pat::kTotalMass, 5.396, 1e-9);  // the paper's 5.4 kg
  EXPECT_STREQ(Pat::kDescription.bodies[1].joint_name, "left_abad");
  EXPECT_STREQ(Pat::kDescription.bodies[3].actuator, "AK80-9");
  EXPECT_DOUBLE_EQ(Pat::kDescription.bodies[3].gear_ratio, 14.0);
  EXPECT_DOUBLE_EQ(Pat::kDescription.bodies[3].actuator_ratio, 9.0);
  EXPECT_STREQ(Pat::kDescription.bodies[1].actuator, "AK60-6");
  // The data sheet's shank collision segment: knee to (0, -+0.004, -0.20), radius 15 mm.
  for (const auto& c : Pat::kDescription.capsules) {
    if (std::strcmp(c.name, "left_shank_capsule") == 0 || std::strcmp(c.name, "right_shank_capsule") == 0) {
      const double side = std::strcmp(c.name, "left_shank_capsule") == 0 ? -1.0 : 1.0;
      EXPECT_NEAR(c.p0[0], 0.0, 1e-15);
      EXPECT_NEAR(c.p0[1], 0.0, 1e-15);
      EXPECT_NEAR(c.p0[2], 0.0, 1e-15);
      EXPECT_NEAR(c.p1[0], 0.0, 1e-15);
      EXPECT_NEAR(c.p1[1], side * 0.004, 1e-15);
      EXPECT_NEAR(c.p1[2], -0.20, 1e-15);
      EXPECT_DOUBLE_EQ(c.radius, 0.015);
    }
  }
}

// The data sheet's standing posture: base 0.45 m up, q = (0.16, -0.46, 1.2, -0.16, -0.46, 1.2).
TEST(modelDescriptionPat, StandingPostureFeetNearTheGround) {
  using robots::Pat;
  Pat::ConfigVector q;
  q << 0, 0, 0.45, 0, 0, 0, 1, 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  const auto d = evaluate<Pat>(q, Pat::TangentVector::Zero());
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d p = d->foot_position[static_cast<std::size_t>(k)];
    RecordProperty(k == 0 ? "left_foot" : "right_foot", std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()));
    EXPECT_NEAR(p.z(), 0.049, 0.001);  // 4.9 cm above the ground: the posture is a little high (codegen/README.md)
    EXPECT_NEAR(p.x(), -0.0352, 0.001);
    EXPECT_NEAR(std::abs(p.y()), 0.1711, 0.001);
  }
  EXPECT_GT(d->foot_position[0].y(), 0.0);  // left first
}

}  // namespace
}  // namespace rmpwbc::test
