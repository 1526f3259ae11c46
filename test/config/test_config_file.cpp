#include "firmware/config/config_file.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace rmpwbc::config {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFile, ReadsSectionsNumbersBooleansAndChoices) {
  auto file = ConfigFile::parse(
      "# a comment\n[wbc]\nkp = 50.5  # 1/s^2\nenabled = true\n[gait]\nregion = extended\nsteps = 3\n", "t.cfg");
  EXPECT_DOUBLE_EQ(file.getDouble("wbc.kp", 0.0, 0.0, 100.0), 50.5);
  EXPECT_TRUE(file.getBool("wbc.enabled", false));
  EXPECT_EQ(file.getChoice("gait.region", "conservative", {"conservative", "extended"}), "extended");
  EXPECT_EQ(file.getInt("gait.steps", 0, 0, 10), 3);
  EXPECT_DOUBLE_EQ(file.getDouble("wbc.absent", 7.0, 0.0, 10.0), 7.0);
  EXPECT_NO_THROW(file.requireAllConsumed());
}

TEST(ConfigFile, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(errorOf([] { ConfigFile::parse("a = 1\nb\n", "x.cfg"); }), "x.cfg:2: expected 'key = value', got 'b'");
  EXPECT_EQ(errorOf([] { ConfigFile::parse("a = 1\na = 2\n", "x.cfg"); }),
            "x.cfg:2: key 'a' is repeated (first on line 1)");
  EXPECT_EQ(errorOf([] { ConfigFile::parse("[open\n", "x.cfg"); }),
            "x.cfg:1: section header is missing its closing ']'");
  EXPECT_EQ(errorOf([] { ConfigFile::parse("a =\n", "x.cfg"); }), "x.cfg:1: key 'a' has no value");
  EXPECT_EQ(errorOf([] {
              auto f = ConfigFile::parse("\nkp = 5x\n", "x.cfg");
              f.getDouble("kp", 0, 0, 10);
            }),
            "x.cfg:2: kp: '5x' is not a finite number");
  EXPECT_EQ(errorOf([] {
              auto f = ConfigFile::parse("kp = nan\n", "x.cfg");
              f.getDouble("kp", 0, 0, 10);
            }),
            "x.cfg:1: kp: 'nan' is not a finite number");
  EXPECT_NE(errorOf([] {
              auto f = ConfigFile::parse("kp = 11\n", "x.cfg");
              f.getDouble("kp", 0, 0, 10);
            }).find("outside the allowed range"),
            std::string::npos);
  EXPECT_EQ(errorOf([] {
              auto f = ConfigFile::parse("on = yes\n", "x.cfg");
              f.getBool("on", false);
            }),
            "x.cfg:1: on: 'yes' is not a boolean (true or false)");
  EXPECT_EQ(errorOf([] {
              auto f = ConfigFile::parse("r = wide\n", "x.cfg");
              f.getChoice("r", "a", {"a", "b"});
            }),
            "x.cfg:1: r: 'wide' is not one of: a, b");
}

TEST(ConfigFile, UnconsumedKeysAreReported) {
  auto file = ConfigFile::parse("[wbc]\nkp = 1\nkpp = 2\n", "x.cfg");
  file.getDouble("wbc.kp", 0, 0, 10);
  EXPECT_EQ(errorOf([&] { file.requireAllConsumed(); }), "x.cfg: unknown keys (misspelt?):\n  line 3: wbc.kpp");
}

TEST(ConfigFile, MissingFileIsAClearError) {
  EXPECT_EQ(errorOf([] { ConfigFile::load("/nonexistent/pat.cfg"); }),
            "/nonexistent/pat.cfg: cannot open configuration file");
}

}  // namespace
}  // namespace rmpwbc::config
