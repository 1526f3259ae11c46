// --set section.key=value: parsed strictly, applied to the file's text so that the strict reader checks the value,
// and refused with a message naming the key when the key is not in the file or is given twice.
#include <gtest/gtest.h>

#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/config/config_overrides.hpp"

namespace {

using rmpwbc::config::applyValueOverrides;
using rmpwbc::config::ConfigError;
using rmpwbc::config::ConfigFile;
using rmpwbc::config::parseValueOverride;

const char* kText =
    "# a file\n"
    "[tvr]\n"
    "kappa_x = -0.16   # (-) gain\n"
    "region = extended\n"
    "\n"
    "[collision]\n"
    "kd = 60 # 1/s damping\n"
    "kp = 40\n";

TEST(ConfigOverrides, AssignmentsParseStrictly) {
  const auto o = parseValueOverride(" collision.kd = 80 ");
  EXPECT_EQ(o.key, "collision.kd");
  EXPECT_EQ(o.value, "80");
  EXPECT_THROW(parseValueOverride("collision.kd"), ConfigError);      // no =
  EXPECT_THROW(parseValueOverride("kd=80"), ConfigError);             // no section
  EXPECT_THROW(parseValueOverride("collision.kd="), ConfigError);     // no value
  EXPECT_THROW(parseValueOverride("collision.k d=1"), ConfigError);   // not a name
  EXPECT_THROW(parseValueOverride("collision.kd=1 # x"), ConfigError);  // a comment would swallow what follows
}

TEST(ConfigOverrides, TheValueIsReplacedInItsSectionAndTheReaderSeesIt) {
  const std::string text = applyValueOverrides(kText, {{"collision.kd", "80"}, {"tvr.region", "conservative"}}, "f");
  ConfigFile file = ConfigFile::parse(text, "f");
  EXPECT_DOUBLE_EQ(file.getDouble("collision.kd", 0.0, 0.0, 1e5), 80.0);
  EXPECT_DOUBLE_EQ(file.getDouble("collision.kp", 0.0, 0.0, 1e5), 40.0);  // its neighbour untouched
  EXPECT_EQ(file.getChoice("tvr.region", "extended", {"extended", "conservative"}), "conservative");
  EXPECT_DOUBLE_EQ(file.getDouble("tvr.kappa_x", 0.0, -5.0, 0.0), -0.16);
  // The comment stays, marked, so that the copy a sweep writes says where the value came from.
  EXPECT_NE(text.find("kd = 80  # (set on the command line)  1/s damping"), std::string::npos) << text;
  // Lines without an override are kept as they were.
  EXPECT_NE(text.find("kappa_x = -0.16   # (-) gain\n"), std::string::npos);
}

TEST(ConfigOverrides, AnUnknownOrRepeatedKeyIsRefusedByName) {
  try {
    applyValueOverrides(kText, {{"collision.kv", "1"}}, "pat.cfg");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pat.cfg: --set collision.kv: no such key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(applyValueOverrides(kText, {{"tvr.kd", "1"}}, "f"), ConfigError);  // kd is in [collision] only
  EXPECT_THROW(applyValueOverrides(kText, {{"collision.kd", "1"}, {"collision.kd", "2"}}, "f"), ConfigError);
  // A value the reader refuses is refused as if it had been typed into the file.
  const std::string text = applyValueOverrides(kText, {{"collision.kd", "fast"}}, "f");
  ConfigFile file = ConfigFile::parse(text, "f");
  EXPECT_THROW(file.getDouble("collision.kd", 0.0, 0.0, 1e5), ConfigError);
}

}  // namespace
