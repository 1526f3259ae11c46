// model-eval: its JSON agrees with the generated model, and bad input gives a clear error and exit status 1.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "rmpwbc/robots/pat_model.hpp"

namespace {

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

RunResult run(const std::string& args, const std::string& stdin_text = "") {
  std::string cmd = std::string(RMPWBC_MODEL_EVAL_EXE) + " " + args;
  if (!stdin_text.empty()) cmd = "printf '%s' '" + stdin_text + "' | " + cmd;
  cmd += " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) r.out += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const char* kStanding = "0 0 0.45 0 0 0 1 0.16 -0.46 1.2 -0.16 -0.46 1.2";
const char* kVelocity = "0.1 0 0 0 0.2 0 1 -1 0.5 0 2 0";

TEST(modelEval, MatchesTheGeneratedModel) {
  const RunResult r = run(std::string("pat --compact --q \"") + kStanding + "\" --v \"" + kVelocity + "\"");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  using rmpwbc::robots::Pat;
  Pat::ConfigVector q;
  Pat::TangentVector v;
  q << 0, 0, 0.45, 0, 0, 0, 1, 0.16, -0.46, 1.2, -0.16, -0.46, 1.2;
  v << 0.1, 0, 0, 0, 0.2, 0, 1, -1, 0.5, 0, 2, 0;
  auto d = std::make_unique<Pat::Data>();
  Pat::updateKinematics(*d, q, v);
  Pat::computeMassMatrix(*d);
  Pat::computeBias(*d);
  Pat::computeGravity(*d);
  Pat::computeFootKinematics(*d);
  for (int r0 = 0; r0 < Pat::kNv; ++r0) {
    EXPECT_NEAR(j["bias"][static_cast<std::size_t>(r0)].get<double>(), d->bias[r0], 1e-12);
    EXPECT_NEAR(j["gravity"][static_cast<std::size_t>(r0)].get<double>(), d->gravity[r0], 1e-12);
    for (int c = 0; c < Pat::kNv; ++c) {
      EXPECT_NEAR(j["mass_matrix"][static_cast<std::size_t>(r0)][static_cast<std::size_t>(c)].get<double>(),
                  d->mass_matrix(r0, c), 1e-12);
    }
  }
  ASSERT_EQ(j["feet"].size(), 2u);
  EXPECT_EQ(j["feet"][0]["name"], "left_foot");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["feet"][1]["position"][static_cast<std::size_t>(k)].get<double>(), d->foot_position[1][k], 1e-12);
    EXPECT_NEAR(j["feet"][0]["jdot_qdot"][static_cast<std::size_t>(k)].get<double>(), d->foot_jdot_qdot[0][k], 1e-12);
  }
  EXPECT_EQ(j["capsules"].size(), 4u);
  EXPECT_EQ(j["frames"].size(), static_cast<std::size_t>(Pat::kNumFrames));
  EXPECT_TRUE(j.contains("conventions"));
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(modelEval, ReferenceAgreesWithGenerated) {
  const std::string args = std::string("pat --compact --q \"") + kStanding + "\" --v \"" + kVelocity + "\"";
  const auto g = nlohmann::json::parse(run(args).out);
  const RunResult rr = run(args + " --reference");
  ASSERT_EQ(rr.exit_code, 0) << rr.out;
  const auto r = nlohmann::json::parse(rr.out);
  EXPECT_EQ(r["model"], "reference");
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_NEAR(g["bias"][i].get<double>(), r["bias"][i].get<double>(), 1e-10);
    for (std::size_t c = 0; c < 12; ++c) {
      EXPECT_NEAR(g["mass_matrix"][i][c].get<double>(), r["mass_matrix"][i][c].get<double>(), 1e-10);
      for (std::size_t row = 0; row < 3; ++row) {
        EXPECT_NEAR(g["feet"][1]["jacobian"][row][c].get<double>(), r["feet"][1]["jacobian"][row][c].get<double>(), 1e-10);
      }
    }
  }
}

TEST(modelEval, JsonOnStdinAndQuaternionNormalisation) {
  const RunResult r = run("--compact",
                          R"({"robot":"mini_cheetah","q":[0,0,0.3,0,0,0,2,0,-0.8,1.6,0,-0.8,1.6,0,-0.8,1.6,0,-0.8,1.6]})");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("warning"), std::string::npos);
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["robot"], "mini_cheetah");
  EXPECT_NEAR(j["q"][6].get<double>(), 1.0, 1e-15);
  EXPECT_EQ(j["warnings"].size(), 1u);
}

TEST(modelEval, BadInputIsRejectedClearly) {
  struct Case {
    std::string args, stdin_text, message;
    int code;
  };
  const Case cases[] = {
      {"pat --q \"1 2 3\"", "", "q has 3 numbers, the robot needs nq = 13", 1},
      {std::string("pat --q \"") + kStanding + "\" --v \"1 2\"", "", "v has 2 numbers, the robot needs nv = 12", 1},
      {"walker --q \"1\"", "", "unknown robot 'walker'", 1},
      {"pat --q \"0 0 0.45 0 0 0 1 0.16 -0.46 1.2 -0.16 -0.46 x\"", "", "malformed number 'x'", 1},
      {"pat --q \"0 0 0.45 0 0 0 0 0.16 -0.46 1.2 -0.16 -0.46 1.2\"", "", "quaternion (q[3..6]) is zero", 1},
      {"", "{\"robot\": \"pat\"", "not valid JSON", 1},
      {"", "{\"robot\": \"pat\", \"q\": \"no\"}", "q must be an array of numbers", 1},
      {"", "[1, 2]", "must be a JSON object", 1},
      {"--frobnicate", "", "not expected: --frobnicate", 2},
      // Issue 18: inputs that used to print hundreds of nulls and exit 0, or hang.
      {"pat --q \"0 0 0.45 1e300 0 0 1 0.16 -0.46 1.2 -0.16 -0.46 1.2\"", "", "has norm 1e+300, outside [1e-3, 1e3]", 1},
      {std::string("pat --q \"") + kStanding + "\" --v \"1e300 0 0 0 0 0 0 0 0 0 0 0\"", "",
       "v[0] = 1e+300 is beyond +-1e4", 1},
      {"pat --q \"0 0 0.45 0 0 0 1 0.16 -0.46 1e5 -0.16 -0.46 1.2\"", "", "q[9] = 100000 is beyond +-1e3", 1},
      {"pat --q \"0x1 0 0.45 0 0 0 1 0.16 -0.46 1.2 -0.16 -0.46 1.2\"", "", "malformed number '0x1'", 1},
      {"", "{\"robot\":\"pat\",\"q\":[0,0,0.45,0,0,0,1e400,0,0,0,0,0,0]}",
       "stdin has a number outside the range of a double: [json.exception.out_of_range.406] number overflow", 1},
      {"< /dev/zero", "", "stdin is larger than 1 MiB", 1},
      {"--v \"1\"", "", "--v requires --q", 2},
  };
  for (const auto& c : cases) {
    const RunResult r = run(c.args, c.stdin_text);
    EXPECT_EQ(r.exit_code, c.code) << c.args << " | " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << " | " << r.out;
  }
}

}  // namespace
