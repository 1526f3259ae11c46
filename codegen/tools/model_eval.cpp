// model-eval: evaluates a generated robot model at one state and prints everything as JSON.
//
//   model-eval pat --q "0 0 0.45 0 0 0 1 0.16 -0.46 1.2 -0.16 -0.46 1.2" --v "0 0 0 0 0 0 0 0 0 0 0 0"
//   echo '{"robot":"pat","q":[...],"v":[...]}' | model-eval
//
// Input and output are documented in codegen/README.md. Exit status: 0 ok, 1 bad input, 2 bad command line.
// Input limits (so the output is never silently non-finite): numbers decimal and finite, |base position| and
// |joint angle| at most 1e3 (m, rad), |velocity| at most 1e4 (m/s, rad/s), the quaternion's norm within
// [1e-3, 1e3] (normalised, with a warning, when not 1), stdin at most 1 MiB; an output that is still not finite
// is an error, never a JSON `null`.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/reference/reference_model.hpp"
#include "codegen/tools/model_eval_input.hpp"
#include "rmpwbc/robots/mini_cheetah_model.hpp"
#include "rmpwbc/robots/pat_model.hpp"

namespace {

using nlohmann::json;

using InputError = rmpwbc::codegen::ModelEvalInputError;

int usage(const std::string& why) {
  std::cerr << "model-eval: " << why << "\n(run model-eval --help for usage)\n";
  return 2;
}

// True if every number in `j` is finite (nlohmann writes NaN and inf as null: a silent loss).
bool allFinite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object()) {
    for (const auto& x : j) {
      if (!allFinite(x)) return false;
    }
  }
  return true;
}

template <class M>
json matrix(const M& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}
template <class V>
json vector(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
json vec3(const std::array<double, 3>& v) { return json::array({v[0], v[1], v[2]}); }

json conventions() {
  return {
      {"q", "base position in world (3), base orientation quaternion x y z w body-to-world (4), joint angles"},
      {"v", "base linear velocity of the base origin in the base frame (3), base angular velocity in the base frame (3), "
            "joint rates"},
      {"equations_of_motion", "mass_matrix * vdot + bias + gravity = S^T tau + sum J_c^T f"},
      {"bias", "Coriolis and centrifugal terms only (no gravity)"},
      {"mass_matrix", "includes gear_ratio^2 * rotor_inertia on each joint's diagonal"},
      {"world", "z up, gravity (0, 0, -9.81) m/s^2"},
      {"jacobian", "point Jacobians map v to the world-frame velocity of the point"},
      {"jdot_qdot", "world-frame acceleration of the point when vdot = 0"},
      {"units", "SI"}};
}

template <class Robot>
json evaluate(const std::vector<double>& qin, const std::vector<double>& vin, const std::string& urdf,
              bool use_reference, json& warnings) {
  typename Robot::ConfigVector q;
  typename Robot::TangentVector v;
  std::vector<std::string> state_warnings;
  rmpwbc::codegen::checkModelEvalState<Robot>(qin, vin, q, v, state_warnings);
  for (const std::string& w : state_warnings) warnings.push_back(w);
  auto d = std::make_unique<typename Robot::Data>();
  Robot::updateKinematics(*d, q, v);
  Robot::computeMassMatrix(*d);
  Robot::computeBias(*d);
  Robot::computeGravity(*d);
  Robot::computeFootKinematics(*d);
  Robot::computeCenterOfMass(*d);
  const auto& desc = Robot::kDescription;

  std::unique_ptr<rmpwbc::codegen::ReferenceModel> ref;
  Eigen::VectorXd qd = q, vd = v;
  if (use_reference) ref = std::make_unique<rmpwbc::codegen::ReferenceModel>(rmpwbc::codegen::ReferenceModel::fromUrdf(urdf));

  json out;
  out["robot"] = desc.name;
  out["model"] = use_reference ? "reference" : "generated";
  out["nq"] = Robot::kNq;
  out["nv"] = Robot::kNv;
  out["q"] = vector(q);
  out["v"] = vector(v);
  out["total_mass"] = Robot::kTotalMass;
  out["conventions"] = conventions();
  if (use_reference) {
    out["mass_matrix"] = matrix(ref->massMatrix(qd));
    out["bias"] = vector(ref->bias(qd, vd));
    out["gravity"] = vector(ref->gravity(qd));
  } else {
    out["mass_matrix"] = matrix(d->mass_matrix);
    out["bias"] = vector(d->bias);
    out["gravity"] = vector(d->gravity);
  }
  json joints = json::array();
  for (int b = 1; b < Robot::kNumBodies; ++b) joints.push_back(desc.bodies[static_cast<std::size_t>(b)].joint_name);
  out["joints"] = joints;
  json bodies = json::array();
  for (int b = 0; b < Robot::kNumBodies; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    bodies.push_back({{"name", desc.bodies[ub].name},
                      {"parent", desc.bodies[ub].parent},
                      {"position", vector(d->body_position[ub])},
                      {"rotation", matrix(d->body_rotation[ub])},
                      {"angular_velocity", vector(d->body_angular_velocity[ub])},
                      {"linear_velocity", vector(d->body_linear_velocity[ub])}});
  }
  out["bodies"] = bodies;
  auto frameJson = [&](int f) {
    const auto uf = static_cast<std::size_t>(f);
    const auto& fd = desc.frames[uf];
    typename Robot::PointJacobian J;
    Eigen::Vector3d a;
    Eigen::Vector3d p = d->frame_position[uf];
    if (use_reference) {
      const Eigen::Vector3d local(fd.position[0], fd.position[1], fd.position[2]);
      p = ref->framePosition(qd, f);
      J = ref->pointJacobian(qd, fd.body, local);
      a = ref->pointJdotQdot(qd, vd, fd.body, local);
    } else {
      Robot::pointJacobian(*d, fd.body, p, J);
      Robot::pointJdotQdot(*d, fd.body, p, a);
    }
    return json{{"name", fd.name}, {"index", f}, {"body", fd.body}, {"body_name", desc.bodies[static_cast<std::size_t>(fd.body)].name},
                {"position", vector(p)}, {"jacobian", matrix(J)}, {"jdot_qdot", vector(a)}};
  };
  json frames = json::array();
  for (int f = 0; f < Robot::kNumFrames; ++f) frames.push_back(frameJson(f));
  out["frames"] = frames;
  json feet = json::array();
  for (int k = 0; k < Robot::kNumFeet; ++k) feet.push_back(frameJson(Robot::kFootFrames[static_cast<std::size_t>(k)]));
  out["feet"] = feet;
  out["foot_radius"] = desc.foot_radius;
  json capsules = json::array();
  for (const auto& c : desc.capsules) {
    auto find = [&](const std::string& n) {
      for (int f = 0; f < Robot::kNumFrames; ++f) {
        if (n == desc.frames[static_cast<std::size_t>(f)].name) return frameJson(f);
      }
      return json();
    };
    capsules.push_back({{"name", c.name}, {"body", c.body}, {"radius", c.radius}, {"p0_body", vec3(c.p0)},
                        {"p1_body", vec3(c.p1)}, {"p0", find(std::string(c.name) + "_p0")},
                        {"p1", find(std::string(c.name) + "_p1")}});
  }
  out["capsules"] = capsules;
  if (use_reference) {
    out["center_of_mass"] = {{"position", vector(ref->centerOfMass(qd))}, {"jacobian", matrix(ref->centerOfMassJacobian(qd))}};
  } else {
    out["center_of_mass"] = {{"position", vector(d->com_position)},
                             {"velocity", vector(d->com_velocity)},
                             {"jacobian", matrix(d->com_jacobian)}};
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "model-eval: evaluates a generated robot model (pat, mini_cheetah) at one state and prints JSON: mass matrix, "
      "bias, gravity, frames, Jacobians, Jdot*qdot (codegen/README.md). The state comes from --q/--v or, without "
      "--q, as a JSON object {\"robot\", \"q\", \"v\"} on stdin (at most 1 MiB).",
      "model-eval");
  app.footer("Numbers separated by spaces and/or commas; v defaults to zeros. Limits: |position|, |joint angle| <= "
             "1e3, |velocity| <= 1e4, quaternion norm in [1e-3, 1e3]. Exit 0 ok, 1 bad input, 2 bad command line.");
  std::string robot, q_text, v_text;
  bool use_reference = false, compact = false;
  app.add_option("robot", robot, "pat or mini_cheetah (with --q)");
  CLI::Option* q_option = app.add_option("--q", q_text, "nq numbers: base position, quaternion x y z w, joints");
  CLI::Option* v_option = app.add_option("--v", v_text, "nv numbers: base linear, base angular, joint rates")
                              ->needs(q_option);
  app.add_flag("--reference", use_reference, "evaluate the run-time reference model from the URDF instead");
  app.add_flag("--compact", compact, "one-line JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage(e.what());
  }
  const bool have_q = q_option->count() > 0;
  bool have_v = v_option->count() > 0;
  json warnings = json::array();
  try {
    std::vector<double> q, v;
    if (have_q) {
      if (robot.empty()) return usage("--q needs a robot name");
      q = rmpwbc::codegen::parseModelEvalList(q_text, "q");
      if (have_v) v = rmpwbc::codegen::parseModelEvalList(v_text, "v");
    } else {
      // Bounded read: an endless stdin (/dev/zero, a stuck pipe of blanks) must not grow without limit.
      std::string text(rmpwbc::codegen::kModelEvalMaxStdinBytes + 1, '\0');
      std::cin.read(text.data(), static_cast<std::streamsize>(text.size()));
      text.resize(static_cast<std::size_t>(std::cin.gcount()));
      rmpwbc::codegen::ModelEvalRequest request = rmpwbc::codegen::parseModelEvalJson(text, robot);
      robot = request.robot;
      q = std::move(request.q);
      v = std::move(request.v);
      have_v = request.has_v;
    }
    json out;
    if (robot == "pat") {
      if (!have_v) v.assign(static_cast<std::size_t>(rmpwbc::robots::Pat::kNv), 0.0);
      out = evaluate<rmpwbc::robots::Pat>(q, v, RMPWBC_PAT_URDF, use_reference, warnings);
    } else if (robot == "mini_cheetah") {
      if (!have_v) v.assign(static_cast<std::size_t>(rmpwbc::robots::MiniCheetah::kNv), 0.0);
      out = evaluate<rmpwbc::robots::MiniCheetah>(q, v, RMPWBC_MINI_CHEETAH_URDF, use_reference, warnings);
    } else {
      throw InputError("unknown robot '" + robot + "' (known: pat, mini_cheetah)");
    }
    if (!allFinite(out)) throw InputError("the model evaluated to non-finite values at this state");
    out["warnings"] = warnings;
    for (const auto& w : warnings) std::cerr << "model-eval: warning: " << w.get<std::string>() << "\n";
    std::cout << (compact ? out.dump() : out.dump(2)) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "model-eval: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
