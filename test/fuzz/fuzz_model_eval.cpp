// libFuzzer target: model-eval's stdin (a JSON object {"robot", "q", "v"}) through the program's own reader and
// state checks (codegen/tools/model_eval_input.hpp), then the generated model at every accepted state. Rejections
// are ModelEvalInputError (expected); any other exception or a crash is a bug, and so is an accepted state at which
// the model is not finite: the input limits exist so that the output is never non-finite.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "codegen/tools/model_eval_input.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace {

template <class Robot>
void evaluateGenerated(const rmpwbc::codegen::ModelEvalRequest& request) {
  typename Robot::ConfigVector q;
  typename Robot::TangentVector v;
  std::vector<double> vin = request.v;
  if (!request.has_v) vin.assign(static_cast<std::size_t>(Robot::kNv), 0.0);
  std::vector<std::string> warnings;
  rmpwbc::codegen::checkModelEvalState<Robot>(request.q, vin, q, v, warnings);
  static auto d = std::make_unique<typename Robot::Data>();
  Robot::updateKinematics(*d, q, v);
  Robot::computeMassMatrix(*d);
  Robot::computeBias(*d);
  Robot::computeGravity(*d);
  Robot::computeFootKinematics(*d);
  Robot::computeCenterOfMass(*d);
  if (!d->mass_matrix.allFinite() || !d->bias.allFinite() || !d->gravity.allFinite() ||
      !d->com_position.allFinite() || !d->com_velocity.allFinite() || !d->com_jacobian.allFinite()) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rmpwbc::codegen::ModelEvalRequest request = rmpwbc::codegen::parseModelEvalJson(text, "");
    if (request.robot == "pat") {
      evaluateGenerated<rmpwbc::robots::Pat>(request);
    } else if (request.robot == "mini_cheetah") {
      evaluateGenerated<rmpwbc::robots::MiniCheetah>(request);
    }
  } catch (const rmpwbc::codegen::ModelEvalInputError&) {
  }
  return 0;
}
