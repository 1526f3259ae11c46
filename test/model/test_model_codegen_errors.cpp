// rmpwbc-codegen on malformed robot descriptions (test/model/urdf_cases/): a non-zero exit status and a message
// naming the file, the element and the problem; never a crash. Also the valid case and bad command lines.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct RunResult {
  int exit_code = -1;
  bool signalled = false;
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(RMPWBC_CODEGEN_EXE) + " " + args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) r.output += buf.data();
  const int status = pclose(p);
  r.signalled = WIFSIGNALED(status);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kCases = RMPWBC_SOURCE_DIR "/test/model/urdf_cases/";
const std::string kOut = RMPWBC_BINARY_DIR "/test/model/codegen_case_model.hpp";

RunResult generate(const std::string& file) {
  return run("--urdf " + kCases + file + " --struct CaseRobot --output " + kOut);
}

struct Case {
  const char* file;
  const char* element;  // must appear in the message
  const char* problem;  // must appear in the message
};

class modelCodegenErrors : public ::testing::TestWithParam<Case> {};

TEST_P(modelCodegenErrors, StopsWithAClearMessage) {
  const Case c = GetParam();
  const RunResult r = generate(c.file);
  EXPECT_FALSE(r.signalled) << r.output;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(c.file), std::string::npos) << "message does not name the file: " << r.output;
  EXPECT_NE(r.output.find(c.element), std::string::npos) << "message does not name the element: " << r.output;
  EXPECT_NE(r.output.find(c.problem), std::string::npos) << "message does not name the problem: " << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, modelCodegenErrors,
    ::testing::Values(Case{"unknown_joint_type.urdf", "joint 'hip'", "unsupported joint type 'prismatic'"},
                      Case{"missing_inertial.urdf", "link 'leg'", "missing <inertial>"},
                      Case{"kinematic_loop.urdf", "<robot>", "loop"},
                      Case{"missing_parent.urdf", "joint 'hip'", "parent link 'ghost' does not exist"},
                      Case{"second_root.urdf", "link 'stray'", "has no parent joint"},
                      Case{"not_positive_definite.urdf", "link 'leg' <inertial> <inertia>", "not positive definite"},
                      Case{"triangle_inequality.urdf", "link 'leg' <inertial> <inertia>", "triangle inequality"},
                      Case{"malformed_number.urdf", "link 'leg' <inertial> <mass>", "malformed number in '0.5kg'"},
                      Case{"malformed_vector.urdf", "joint 'hip' <origin>", "expected 3 number(s), got 2"},
                      Case{"missing_transmission_field.urdf", "transmission 'hip_transmission' <actuator>",
                           "missing <rotorInertia>"},
                      Case{"missing_transmission.urdf", "joint 'hip'", "no <transmission> names this joint"},
                      Case{"malformed_xml.urdf", "malformed_xml.urdf", "malformed XML"},
                      Case{"missing_limit.urdf", "joint 'hip'", "needs <limit"},
                      Case{"does_not_exist.urdf", "does_not_exist.urdf", "cannot open the file"}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      std::string n = param_info.param.file;
      n = n.substr(0, n.find('.'));
      std::string out;
      bool up = true;
      for (char ch : n) {
        if (ch == '_') {
          up = true;
        } else {
          out += up ? static_cast<char>(ch - 'a' + 'A') : ch;
          up = false;
        }
      }
      return out;
    });

TEST(modelCodegen, ValidCaseGenerates) {
  const RunResult r = generate("valid.urdf");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  FILE* f = std::fopen(kOut.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
}

TEST(modelCodegen, BadCommandLines) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("--urdf").exit_code, 2);
  EXPECT_EQ(run("--frobnicate").exit_code, 2);
  EXPECT_EQ(run("--urdf " + kCases + "valid.urdf --struct 9bad --output " + kOut).exit_code, 2);
  // Issue 18: names that pass as identifiers but cannot compile, and files that are not URDF files.
  for (const char* name : {"class", "int", "Eigen", "std", "__x", "_Upper"}) {
    const RunResult r = run("--urdf " + kCases + "valid.urdf --struct " + name + " --output " + kOut);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find(std::string("--struct '") + name + "'"), std::string::npos) << r.output;
  }
  const RunResult dir = run("--urdf /tmp --check");
  EXPECT_EQ(dir.exit_code, 1) << dir.output;
  EXPECT_NE(dir.output.find("/tmp: is a directory, not a URDF file"), std::string::npos) << dir.output;
  const RunResult zero = run("--urdf /dev/zero --check");  // used to hang
  EXPECT_EQ(zero.exit_code, 1) << zero.output;
  EXPECT_NE(zero.output.find("/dev/zero: is not a regular file"), std::string::npos) << zero.output;
  EXPECT_EQ(run("--urdf " + kCases + "valid.urdf --check --struct X").exit_code, 2);
  const RunResult check = run("--urdf " + kCases + "valid.urdf --check");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("ok"), std::string::npos);
}

}  // namespace
