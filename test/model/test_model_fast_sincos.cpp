// model::fastSinCos, used by the generated models for every joint angle, against the C library.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "firmware/model/fast_sincos.hpp"

namespace {

TEST(modelFastSinCos, AgreesWithTheLibrary) {
  std::mt19937_64 rng(7);
  double worst = 0.0;
  auto check = [&](double x) {
    double s = 0.0, c = 0.0;
    rmpwbc::model::fastSinCos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  };
  std::uniform_real_distribution<double> joint(-12.5, 12.5), wide(-1e5, 1e5), small(-1e-6, 1e-6);
  for (int k = 0; k < 200000; ++k) check(joint(rng));
  for (int k = 0; k < 20000; ++k) check(wide(rng));
  for (int k = 0; k < 20000; ++k) check(small(rng));
  for (int k = -64; k <= 64; ++k) {  // quadrant boundaries
    const double b = k * 0.78539816339744830962;
    check(b);
    check(std::nextafter(b, 1e9));
    check(std::nextafter(b, -1e9));
  }
  EXPECT_LT(worst, 1e-15);
}

TEST(modelFastSinCos, SmallAnglesKeepRelativeAccuracy) {
  for (double x : {1e-300, 1e-20, 1e-10, -3e-8}) {
    double s = 0.0, c = 0.0;
    rmpwbc::model::fastSinCos(x, s, c);
    EXPECT_NEAR(s / x, 1.0, 1e-15);
    EXPECT_NEAR(c, std::cos(x), 1e-16);
  }
}

TEST(modelFastSinCos, NonFiniteInputGivesNaN) {
  for (double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    double s = 0.0, c = 0.0;
    rmpwbc::model::fastSinCos(x, s, c);
    EXPECT_TRUE(std::isnan(s));
    EXPECT_TRUE(std::isnan(c));
  }
  double s = 0.0, c = 0.0;
  rmpwbc::model::fastSinCos(1e300, s, c);  // the library fallback
  EXPECT_EQ(s, std::sin(1e300));
  EXPECT_EQ(c, std::cos(1e300));
}

}  // namespace

namespace {

TEST(modelFastSinCos, LanesAgreeWithScalar) {
  using L2 = rmpwbc::model::LaneTypes<2>;
  using L4 = rmpwbc::model::LaneTypes<4>;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> joint(-12.5, 12.5);
  for (int k = 0; k < 10000; ++k) {
    const double a0 = joint(rng);
    const double a1 = joint(rng);
    const L2::Real x2{a0, a1};
    const double b0 = joint(rng);
    const double b1 = joint(rng);
    const double b2 = joint(rng);
    const double b3 = joint(rng);
    const L4::Real x4{b0, b1, b2, b3};
    L2::Real s2, c2;
    L4::Real s4, c4;
    rmpwbc::model::fastSinCosLanes<2>(x2, s2, c2);
    rmpwbc::model::fastSinCosLanes<4>(x4, s4, c4);
    for (int l = 0; l < 4; ++l) {
      double s = 0.0, c = 0.0;
      if (l < 2) {
        rmpwbc::model::fastSinCos(x2[l], s, c);
        ASSERT_EQ(s, s2[l]);
        ASSERT_EQ(c, c2[l]);
      }
      rmpwbc::model::fastSinCos(x4[l], s, c);
      ASSERT_EQ(s, s4[l]);
      ASSERT_EQ(c, c4[l]);
    }
  }
  // An out-of-range lane sends the whole vector to the library fallback.
  const L2::Real big{1e300, 0.5};
  L2::Real s, c;
  rmpwbc::model::fastSinCosLanes<2>(big, s, c);
  EXPECT_EQ(s[0], std::sin(1e300));
  EXPECT_NEAR(s[1], std::sin(0.5), 1e-16);
}

}  // namespace
