// Self-collision avoidance for a robot whose base is held fixed (welded), four ways on one whole-body controller:
//
//   none  the WBC alone: body tasks (orientation, position) first, then an attractor RMP per foot, resolved in
//         the body tasks' null space (wbc/whole_body_controller.hpp) -> qdd_nom
//   APF   qdd_nom plus a position-only repulsive force at each pair's witness points (apf_repulsion.hpp)
//   CBF   the WBC's foot tracking as a QP in the joint accelerations, with one exponential CBF row per pair and
//         the joints' torque limits as constraints (exponential_cbf.hpp, firmware/qp)
//   RMP   the WBC with a collision RMP per pair in its RMP tree (the project's method)
//
// Every method ends in the same inverse dynamics. With the base welded, its acceleration is zero and the weld
// supplies the base wrench, so the joint torques are tau = A_jj qdd_j + (b + g)_j (+ J_x^T F for the APF), clamped
// to the joints' effort limits. WBIC is not used: its floating-base relaxation assumes a free base.
//
// The CBF-QP's cost is the WBC's own: with the base acceleration zero the RMP root (f, M) of the attractors gives
// min 0.5 qdd_j^T M_jj qdd_j - f_j^T qdd_j, whose unconstrained minimiser is qdd_nom (M_jj = sum J_f^T Lambda_f J_f,
// the feet's operational-space metrics). So "CBF with no constraint active" is exactly "none" (tested), and the
// methods differ only in how they avoid collisions. A QP that the solver reports infeasible (or fails) is
// counted in the status and the tick falls back to qdd_nom: the collision constraints are then not enforced, and
// the count says how often.
//
// Fixed-size throughout; update() allocates nothing and throws nothing (tested).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include "firmware/collision/apf_repulsion.hpp"
#include "firmware/collision/capsule_pair_task.hpp"
#include "firmware/collision/exponential_cbf.hpp"
#include "firmware/qp/dense_qp_solver.hpp"
#include "firmware/wbc/whole_body_controller.hpp"

namespace rmpwbc::collision {

enum class CollisionMethod : std::uint8_t { kNone, kApf, kCbf, kRmp };

constexpr const char* toString(CollisionMethod m) {
  switch (m) {
    case CollisionMethod::kNone: return "none";
    case CollisionMethod::kApf: return "apf";
    case CollisionMethod::kCbf: return "cbf";
    case CollisionMethod::kRmp: return "rmp";
  }
  return "unknown";
}

// "none", "apf", "cbf", "rmp"; false for anything else.
constexpr bool parseCollisionMethod(std::string_view s, CollisionMethod& m) {
  for (CollisionMethod c : {CollisionMethod::kNone, CollisionMethod::kApf, CollisionMethod::kCbf, CollisionMethod::kRmp}) {
    if (s == toString(c)) {
      m = c;
      return true;
    }
  }
  return false;
}

struct FixedBaseCollisionConfig {
  CollisionMethod method = CollisionMethod::kNone;
  wbc::WbcConfig wbc{};    // hierarchy, foot attractor gains (swing_foot), collision RMP parameters (collision)
  ApfParams apf{};
  CbfParams cbf{};
  bool cbf_torque_limits = true;         // the joints' effort limits as QP rows (else only clamped afterwards)
  double cbf_regularisation = 1e-9;      // relative to max diag(M_jj), added to the QP Hessian's diagonal
  qp::QpSettings qp{};
};

template <class Robot, int kMaxPairs>
class FixedBaseCollisionController {
 public:
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNumJoints = Robot::kNumJoints;
  static constexpr int kNumFeet = Robot::kNumFeet;
  static constexpr int kMaxRows = kMaxPairs + 2 * kNumJoints;
  using Data = typename Robot::Data;
  using Wbc = wbc::WholeBodyController<Robot, kMaxPairs>;
  using CapsulePair = typename Wbc::CapsulePair;
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
  using JointMatrix = Eigen::Matrix<double, kNumJoints, kNumJoints>;
  using Solver = qp::DenseQpSolver<kNumJoints, 0, kMaxRows>;

  struct Command {
    wbc::OrientationReference body_orientation{};
    wbc::PointReference body_position{};
    std::array<wbc::PointReference, kNumFeet> foot{};  // world frame
    std::array<CapsulePair, static_cast<std::size_t>(kMaxPairs)> pairs{};
    int num_pairs = 0;
  };

  enum class Result : std::uint8_t { kOk, kInvalidCommand, kWbcFailed, kCbfInfeasible, kCbfFailed, kNonFinite };

  struct Status {
    Result result = Result::kInvalidCommand;
    typename Wbc::Result wbc = Wbc::Result::kInvalidCommand;
    qp::QpStatus qp = qp::QpStatus::kInvalidInput;  // CBF only
    int qp_iterations = 0;
    int active_pairs = 0;       // pairs acting this tick: APF in range, CBF row active, RMP metric non-zero
    int saturated_joints = 0;   // joints whose torque was clamped to the effort limit
    double min_distance = std::numeric_limits<double>::infinity();  // m, over the commanded pairs
    double cbf_min_residual = std::numeric_limits<double>::infinity();  // min over rows of the barrier condition
  };

  struct Output {
    JointVector qdd = JointVector::Zero();      // joint accelerations the torques are computed for (APF: nominal)
    JointVector tau = JointVector::Zero();      // N m, clamped to the effort limits
    Status status{};
  };

  explicit FixedBaseCollisionController(const FixedBaseCollisionConfig& config = {}) {
    for (int j = 0; j < kNumJoints; ++j)
      effort_limit_[j] = Robot::kDescription.bodies[static_cast<std::size_t>(j + 1)].effort_limit;
    setConfig(config);
  }

  // Start-up. Refuses (returns false, keeps the old config) negative or non-finite gains and a non-positive
  // APF range.
  bool setConfig(const FixedBaseCollisionConfig& config) {
    const auto ok = [](double x) { return std::isfinite(x) && x >= 0.0; };
    if (!ok(config.apf.kp) || !(config.apf.range > 0.0) || !std::isfinite(config.apf.range) || !ok(config.cbf.a1) ||
        !ok(config.cbf.a2) || !ok(config.cbf_regularisation))
      return false;
    wbc::WbcConfig w = config.wbc;
    w.kinematic_swing_foot_task = false;  // joint position targets are not used: torque control
    if (!wbc_.setConfig(w)) return false;
    config_ = config;
    config_.wbc = w;
    solver_.setSettings(config_.qp);
    return true;
  }
  [[nodiscard]] const FixedBaseCollisionConfig& config() const { return config_; }

  void reset() {
    solver_.resetWarmStart();
    infeasible_ticks_ = 0;
    failed_ticks_ = 0;
  }

  // d: Wbc::computeModel for the current state (kinematics, M, b, g, feet).
  void update(const Data& d, const Command& cmd, Output& out);

  // Ticks since reset() whose CBF-QP was infeasible / failed otherwise (fell back to qdd_nom).
  [[nodiscard]] std::int64_t infeasibleTicks() const { return infeasible_ticks_; }
  [[nodiscard]] std::int64_t failedTicks() const { return failed_ticks_; }
  // Introspection for tests and benchmarks.
  [[nodiscard]] const JointVector& nominalAcceleration() const { return qdd_nom_; }
  [[nodiscard]] const Wbc& wholeBodyController() const { return wbc_; }
  [[nodiscard]] const typename Solver::Problem& cbfProblem() const { return problem_; }
  [[nodiscard]] const Solver& cbfSolver() const { return solver_; }
  [[nodiscard]] const rmp::DistanceTaskState<kNv>& pairTask(int i) const { return tasks_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const geometry::CapsuleDistance& pairGeometry(int i) const {
    return geometry_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double effortLimit(int joint) const { return effort_limit_[joint]; }

 private:
  bool validCommand(const Command& cmd) const {
    if (cmd.num_pairs < 0 || cmd.num_pairs > kMaxPairs) return false;
    for (int i = 0; i < cmd.num_pairs; ++i) {
      const CapsulePair& p = cmd.pairs[static_cast<std::size_t>(i)];
      if (p.capsule_a < 0 || p.capsule_a >= Robot::kNumCapsules || p.capsule_b < 0 ||
          p.capsule_b >= Robot::kNumCapsules || p.capsule_a == p.capsule_b)
        return false;
    }
    return true;  // the references are checked by the WBC
  }

  // A welded robot is safe with its motors off.
  void safeOutput(Output& out) const {
    out.qdd.setZero();
    out.tau.setZero();
  }

  void evaluatePairs(const Data& d, const Command& cmd, Status& st) {
    for (int i = 0; i < cmd.num_pairs; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      evaluateCapsulePairTask<Robot>(d, cmd.pairs[ui].capsule_a, cmd.pairs[ui].capsule_b,
                                     config_.wbc.collision.include_normal_rate, geometry_[ui], tasks_[ui]);
      st.min_distance = std::min(st.min_distance, tasks_[ui].x);
    }
  }

  template <class Block>
  void apf(const Data& d, const Command& cmd, const Block& Ajj, Status& st) {
    evaluatePairs(d, cmd, st);
    bool factored = false;
    for (int i = 0; i < cmd.num_pairs; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (apfRepulsiveAcceleration(tasks_[ui].x, config_.apf) <= 0.0) continue;
      if (!factored) {
        Ajj_llt_.compute(Ajj);
        factored = true;
      }
      const JointVector jx = tasks_[ui].J.template tail<kNumJoints>().transpose();
      const double inv_mass = jx.dot(Ajj_llt_.solve(jx));  // J_x A_jj^-1 J_x^T
      if (!(inv_mass > 0.0)) continue;
      const ApfWitnessForces f = apfWitnessForces(tasks_[ui].x, geometry_[ui].normal, 1.0 / inv_mass, config_.apf);
      tau_extra_ += jx * f.magnitude;  // J_a^T F n - J_b^T F n = J_x^T F
      ++st.active_pairs;
    }
  }

  template <class Block>
  void cbf(const Data& d, const Command& cmd, const Block& Ajj, Status& st, Output& out) {
    evaluatePairs(d, cmd, st);
    const auto& M = wbc_.rootRmp().M;
    problem_.num_vars = kNumJoints;
    problem_.num_eq = 0;
    problem_.H = M.template bottomRightCorner<kNumJoints, kNumJoints>();
    const double reg = config_.cbf_regularisation * problem_.H.diagonal().cwiseAbs().maxCoeff();
    problem_.H.diagonal().array() += reg;
    problem_.g.noalias() = -(problem_.H * qdd_nom_);
    int row = 0;
    for (int i = 0; i < cmd.num_pairs; ++i, ++row) {
      const auto& t = tasks_[static_cast<std::size_t>(i)];
      problem_.A_in.row(row) = t.J.template tail<kNumJoints>();
      problem_.b_in(row) = cbfLowerBound(t.x, t.xd, t.jdot_qdot, config_.cbf);
    }
    if (config_.cbf_torque_limits) {
      // -tau_max <= A_jj qdd + n <= tau_max
      for (int j = 0; j < kNumJoints; ++j, row += 2) {
        problem_.A_in.row(row) = Ajj.row(j);
        problem_.b_in(row) = -effort_limit_[j] - nonlinear_[j];
        problem_.A_in.row(row + 1) = -Ajj.row(j);
        problem_.b_in(row + 1) = nonlinear_[j] - effort_limit_[j];
      }
    }
    problem_.num_ineq = row;
    st.qp = solver_.solve(problem_, x_);
    st.qp_iterations = solver_.info().iterations;
    if (st.qp != qp::QpStatus::kOptimal) {
      if (st.qp == qp::QpStatus::kInfeasible) {
        ++infeasible_ticks_;
        st.result = Result::kCbfInfeasible;
      } else {
        ++failed_ticks_;
        st.result = Result::kCbfFailed;
      }
      out.qdd = qdd_nom_;
      return;
    }
    out.qdd = x_;
    for (int i = 0; i < cmd.num_pairs; ++i) {
      if (solver_.isInequalityActive(i)) ++st.active_pairs;
      const auto& t = tasks_[static_cast<std::size_t>(i)];
      const double hdd = t.J.template tail<kNumJoints>().dot(x_) + t.jdot_qdot;
      st.cbf_min_residual = std::min(st.cbf_min_residual, cbfResidual(t.x, t.xd, hdd, config_.cbf));
    }
  }

  FixedBaseCollisionConfig config_{};
  std::array<double, kNumJoints> effort_limit_{};
  Wbc wbc_{};
  typename Wbc::Command wbc_cmd_{};
  typename Wbc::Output wbc_out_{};
  JointVector qdd_nom_ = JointVector::Zero();
  JointVector nonlinear_ = JointVector::Zero();
  JointVector tau_extra_ = JointVector::Zero();
  Eigen::LLT<JointMatrix> Ajj_llt_{};
  std::array<rmp::DistanceTaskState<kNv>, static_cast<std::size_t>(kMaxPairs)> tasks_{};
  std::array<geometry::CapsuleDistance, static_cast<std::size_t>(kMaxPairs)> geometry_{};
  typename Solver::Problem problem_{};
  Solver solver_{};
  typename Solver::VarVector x_ = Solver::VarVector::Zero();
  std::int64_t infeasible_ticks_ = 0;
  std::int64_t failed_ticks_ = 0;
};

// Outside the class so that an explicit instantiation declaration keeps other units from compiling it again
// (sim_host/experiments/self_collision/mc_collision_controller.hpp).
template <class Robot, int kMaxPairs>
void FixedBaseCollisionController<Robot, kMaxPairs>::update(const Data& d, const Command& cmd, Output& out) {
  Status& st = out.status;
  st = Status{};
  if (!validCommand(cmd)) {
    safeOutput(out);
    st.result = Result::kInvalidCommand;
    return;
  }
  wbc_cmd_ = wbc_.defaultCommand();
  wbc_cmd_.in_contact.fill(false);
  wbc_cmd_.body_orientation = cmd.body_orientation;
  wbc_cmd_.body_position = cmd.body_position;
  wbc_cmd_.swing_foot = cmd.foot;
  const bool rmp = config_.method == CollisionMethod::kRmp;
  wbc_cmd_.num_collision_pairs = rmp ? cmd.num_pairs : 0;
  if (rmp) wbc_cmd_.collision_pairs = cmd.pairs;
  wbc_.update(d, wbc_cmd_, wbc_out_);
  st.wbc = wbc_out_.status.result;
  if (st.wbc != Wbc::Result::kOk) {
    safeOutput(out);
    st.result = Result::kWbcFailed;
    return;
  }
  qdd_nom_ = wbc_out_.qdd_cmd.template tail<kNumJoints>();
  const auto Ajj = d.mass_matrix.template bottomRightCorner<kNumJoints, kNumJoints>();
  nonlinear_ = (d.bias + d.gravity).template tail<kNumJoints>();
  tau_extra_.setZero();
  out.qdd = qdd_nom_;
  st.result = Result::kOk;

  switch (config_.method) {
    case CollisionMethod::kNone: evaluatePairs(d, cmd, st); break;
    case CollisionMethod::kRmp:
      st.active_pairs = wbc_out_.status.active_collision_pairs;
      st.min_distance = wbc_out_.status.min_collision_distance;
      break;
    case CollisionMethod::kApf: apf(d, cmd, Ajj, st); break;
    case CollisionMethod::kCbf: cbf(d, cmd, Ajj, st, out); break;
  }

  out.tau.noalias() = Ajj * out.qdd;
  out.tau += nonlinear_ + tau_extra_;
  for (int j = 0; j < kNumJoints; ++j) {
    const double lim = effort_limit_[j];
    if (std::abs(out.tau[j]) > lim) {
      ++st.saturated_joints;
      out.tau[j] = std::clamp(out.tau[j], -lim, lim);
    }
  }
  if (!out.tau.allFinite() || !out.qdd.allFinite()) {
    safeOutput(out);
    st.result = Result::kNonFinite;
  }
}

}  // namespace rmpwbc::collision
