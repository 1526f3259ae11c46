// model-eval's input: the state given as text (--q/--v) or as a JSON object on stdin, and its checks. Kept apart
// from the evaluation so that the fuzz target (test/fuzz/fuzz_model_eval.cpp) runs exactly the code the program
// runs on untrusted input. Every rejection is a ModelEvalInputError with a message for the user (exit status 1).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rmpwbc::codegen {

struct ModelEvalInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Limits, so the output is never silently non-finite (codegen/README.md).
inline constexpr double kModelEvalMaxPosition = 1e3;   // m or rad: beyond, sin/cos lose all precision
inline constexpr double kModelEvalMaxVelocity = 1e4;   // m/s or rad/s: beyond, the bias terms (v^2) approach overflow
inline constexpr std::size_t kModelEvalMaxStdinBytes = 1 << 20;

struct ModelEvalRequest {
  std::string robot;
  std::vector<double> q, v;
  bool has_v = false;  // false: v defaults to zeros
};

// "0 0 0.45, 0 ..." -> numbers (spaces and/or commas; each token decimal, finite, whole). `what` names the list.
std::vector<double> parseModelEvalList(std::string_view text, const char* what);

// The stdin form {"robot": "...", "q": [...], "v": [...]}. `robot_from_command_line` (may be empty) must agree with
// the object's robot. Text longer than kModelEvalMaxStdinBytes is refused.
ModelEvalRequest parseModelEvalJson(std::string_view text, const std::string& robot_from_command_line);

std::string shortNumber(double x);

// Checks q and v against Robot's sizes and the limits above and returns them as the model's vectors, the
// quaternion normalised (with a warning appended) when its norm is not 1.
template <class Robot>
void checkModelEvalState(const std::vector<double>& qin, const std::vector<double>& vin,
                         typename Robot::ConfigVector& q, typename Robot::TangentVector& v,
                         std::vector<std::string>& warnings) {
  if (static_cast<int>(qin.size()) != Robot::kNq) {
    throw ModelEvalInputError("q has " + std::to_string(qin.size()) + " numbers, the robot needs nq = " +
                              std::to_string(Robot::kNq));
  }
  if (static_cast<int>(vin.size()) != Robot::kNv) {
    throw ModelEvalInputError("v has " + std::to_string(vin.size()) + " numbers, the robot needs nv = " +
                              std::to_string(Robot::kNv));
  }
  for (int k = 0; k < Robot::kNq; ++k) q[k] = qin[static_cast<std::size_t>(k)];
  for (int k = 0; k < Robot::kNv; ++k) v[k] = vin[static_cast<std::size_t>(k)];
  if (!q.allFinite() || !v.allFinite()) throw ModelEvalInputError("q and v must be finite numbers");
  for (int k = 0; k < Robot::kNq; ++k) {
    if ((k < 3 || k >= 7) && std::abs(q[k]) > kModelEvalMaxPosition) {
      throw ModelEvalInputError("q[" + std::to_string(k) + "] = " + shortNumber(q[k]) + " is beyond +-1e3 (m or rad)");
    }
  }
  for (int k = 0; k < Robot::kNv; ++k) {
    if (std::abs(v[k]) > kModelEvalMaxVelocity) {
      throw ModelEvalInputError("v[" + std::to_string(k) + "] = " + shortNumber(v[k]) +
                                " is beyond +-1e4 (m/s or rad/s)");
    }
  }
  // stableNorm: the plain norm of a 1e300 quaternion overflows to inf and normalises it to NaN.
  const double qn = q.template segment<4>(3).stableNorm();
  if (qn < 1e-6) throw ModelEvalInputError("the base quaternion (q[3..6]) is zero");
  if (qn < 1e-3 || qn > 1e3) {
    throw ModelEvalInputError("the base quaternion (q[3..6]) has norm " + shortNumber(qn) +
                              ", outside [1e-3, 1e3]: not a rotation written with a scale error");
  }
  if (std::abs(qn - 1.0) > 1e-9) {
    warnings.push_back("the base quaternion had norm " + std::to_string(qn) + " and was normalised");
    q.template segment<4>(3) /= qn;
  }
}

}  // namespace rmpwbc::codegen
