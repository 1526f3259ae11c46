#include "firmware/config/config_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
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

namespace rmpwbc::config {
namespace {

std::string loadError(const std::string& path) {
  try {
    ConfigFile::load(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Not a regular, non-empty, bounded text file: refused at once (before, a directory, /dev/null and an empty file
// read as "no keys" and ran on defaults, /dev/zero never returned).
TEST(ConfigFile, RefusesWhatIsNotAConfigurationFile) {
  EXPECT_EQ(loadError("/tmp"), "/tmp: is a directory, not a configuration file");
  EXPECT_NE(loadError("/dev/null").find("is not a regular file"), std::string::npos);
  EXPECT_NE(loadError("/dev/zero").find("is not a regular file"), std::string::npos);
  const std::string empty = writeTemp("empty.cfg", "");
  EXPECT_EQ(loadError(empty), empty + ": the file is empty (no 'key = value' lines)");
  const std::string comments = writeTemp("comments.cfg", "# nothing but a comment\n\n");
  EXPECT_EQ(loadError(comments), comments + ": the file is empty (no 'key = value' lines)");
  const std::string big = writeTemp("big.cfg", std::string(ConfigFile::kMaxFileBytes + 1, '#'));
  EXPECT_NE(loadError(big).find("more than a configuration file's limit"), std::string::npos);
  const std::string nul = writeTemp("nul.cfg", std::string("a = 1\n\0b = 2\n", 13));
  EXPECT_EQ(loadError(nul), nul + ": contains NUL bytes, not a text file");
  const std::string good = writeTemp("good.cfg", "a = 1\n");
  EXPECT_EQ(loadError(good), "");
}

// Numbers are decimal, whole and finite: no hexadecimal, no wrap-around, no trailing junk, no infinity.
TEST(ConfigFile, NumbersAreStrictlyDecimal) {
  auto f = ConfigFile::parse("h = 0x10\ni = 0x10\nbig = 99999999999999999999999\nplus = 1e400\ns = 1.5e-3\nn = -4\n",
                             "x.cfg");
  EXPECT_EQ(errorOf([&] { f.getDouble("h", 0, -1e9, 1e9); }), "x.cfg:1: h: '0x10' is not a finite number");
  EXPECT_EQ(errorOf([&] { f.getInt("i", 0, -100, 100); }), "x.cfg:2: i: '0x10' is not an integer");
  EXPECT_NE(errorOf([&] { f.getInt("big", 0, 0, 100); }).find("x.cfg:3: big: '99999999999999999999999' is out of range"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { f.getDouble("plus", 0, 0, 1e9); }), "x.cfg:4: plus: '1e400' is not a finite number");
  EXPECT_DOUBLE_EQ(f.getDouble("s", 0, 0, 1), 1.5e-3);
  EXPECT_EQ(f.getInt("n", 0, -10, 10), -4);
}

// A key the program reads but the file lacks is recorded with its default; requireAllPresent refuses the file.
TEST(ConfigFile, MissingKeysAreRecordedAndRefused) {
  auto f = ConfigFile::parse("[gait]\nperiod = 0.4\n", "x.cfg");
  EXPECT_DOUBLE_EQ(f.getDouble("gait.period", 0.6, 0.1, 5.0), 0.4);
  EXPECT_DOUBLE_EQ(f.getDouble("gait.load", 0.02, 0.0, 1.0), 0.02);
  EXPECT_EQ(f.getInt("mpc.steps", 10, 1, 20), 10);
  EXPECT_TRUE(f.getBool("mpc.enabled", true));
  EXPECT_EQ(f.getChoice("tvr.region", "extended", {"conservative", "extended"}), "extended");
  f.getDouble("gait.load", 0.02, 0.0, 1.0);  // asked twice, listed once
  ASSERT_EQ(f.missingKeys().size(), 4u);
  EXPECT_EQ(f.missingKeys()[0].key, "gait.load");
  EXPECT_EQ(f.missingKeys()[0].fallback, "0.02");
  EXPECT_EQ(f.missingKeys()[3].fallback, "extended");
  EXPECT_EQ(errorOf([&] { f.requireAllPresent(); }),
            "x.cfg: 4 key(s) missing; a configuration must name every key the controller reads:\n"
            "  gait.load (the default would be 0.02)\n  mpc.steps (the default would be 10)\n"
            "  mpc.enabled (the default would be true)\n  tvr.region (the default would be extended)");
  auto complete = ConfigFile::parse("a = 1\n", "y.cfg");
  complete.getDouble("a", 0, 0, 2);
  EXPECT_NO_THROW(complete.requireAllPresent());
}

}  // namespace
}  // namespace rmpwbc::config
