// Self-collision avoidance for a robot whose base is held fixed (welded), four ways on one whole-body controller:
//
//   none  the WBC alone: body tasks (orientation, position) first, then an attractor RMP per foot, resolved in
//         the body tasks' null space (wbc/whole_body_controller.hpp) -> qdd_nom
//   APF   qdd_nom plus a position-only repulsive force at each pair's witness points (apf_repulsion.hpp)
//   CBF   the WBC's foot tracking as a QP in the joint accelerations, with one exponential CBF row per pair
//         (optionally only for pairs closer than an activation distance; optionally relaxed by a penalised slack
//         per row) and the joints' torque limits as constraints (exponential_cbf.hpp, firmware/qp)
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
// Slack-relaxed CBF (as practice uses it, so that conflicting rows never drop the whole filter): each barrier row
// gets a slack s_i >= 0 (m/s^2, the row's units), J_i qdd + s_i >= b_i, penalised by rho_lin s_i + rho_quad s_i^2/2.
// The linear term makes the penalty exact: if the hard QP is feasible and its multipliers are below rho_lin (N),
// the relaxed QP has the same solution with s = 0 (KKT: the slack's own multiplier rho_lin - lambda_i >= 0); the
// quadratic term keeps the Hessian positive definite for the dual active-set solver. The torque rows stay hard:
// with the slacks the problem is feasible whenever the torque box is, which it always is.
//
// Torque limits (TorqueLimitMode): kCbfOnly (the CBF's QP has them as rows, the others only clamp afterwards: the
// original, unequal comparison), kAllMethods (the CBF has the rows; none, APF and RMP project their acceleration
// onto the torque box in the same metric: min 0.5 (qdd - qdd_m)^T M_jj (qdd - qdd_m) s.t. |A_jj qdd + n| <= tau_max,
// with M_jj the method's own RMP root metric, so for the RMP the collision leaves' priority is kept), kNone (no
// method knows them; every torque is clamped afterwards).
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

// Which methods know the joints' torque limits (see the header comment).
enum class TorqueLimitMode : std::uint8_t { kCbfOnly, kAllMethods, kNone };

constexpr const char* toString(TorqueLimitMode m) {
  switch (m) {
    case TorqueLimitMode::kCbfOnly: return "cbf-only";
    case TorqueLimitMode::kAllMethods: return "all";
    case TorqueLimitMode::kNone: return "none";
  }
  return "unknown";
}

constexpr bool parseTorqueLimitMode(std::string_view s, TorqueLimitMode& m) {
  for (TorqueLimitMode c : {TorqueLimitMode::kCbfOnly, TorqueLimitMode::kAllMethods, TorqueLimitMode::kNone}) {
    if (s == toString(c)) {
      m = c;
      return true;
    }
  }
  return false;
}

struct CbfSlackParams {
  bool enabled = false;
  double linear = 1e5;    // N: rho_lin, above every multiplier of a feasible hard QP (then s = 0: exact penalty)
  double quadratic = 1.0; // kg: rho_quad, strict convexity in the slacks
};

struct FixedBaseCollisionConfig {
  CollisionMethod method = CollisionMethod::kNone;
  wbc::WbcConfig wbc{};    // hierarchy, foot attractor gains (swing_foot), collision RMP parameters (collision)
  ApfParams apf{};
  CbfParams cbf{};
  CbfSlackParams cbf_slack{};
  // m: barrier rows only for pairs closer than this (infinity: a row for every pair, at every distance).
  double cbf_activation_distance = std::numeric_limits<double>::infinity();
  TorqueLimitMode torque_limits = TorqueLimitMode::kCbfOnly;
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
  // The slack-relaxed CBF: joint accelerations and one slack per barrier row; barrier, slack >= 0, torque rows.
  static constexpr int kMaxSlackVars = kNumJoints + kMaxPairs;
  static constexpr int kMaxSlackRows = 2 * kMaxPairs + 2 * kNumJoints;
  using Data = typename Robot::Data;
  using Wbc = wbc::WholeBodyController<Robot, kMaxPairs>;
  using CapsulePair = typename Wbc::CapsulePair;
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
  using JointMatrix = Eigen::Matrix<double, kNumJoints, kNumJoints>;
  using Solver = qp::DenseQpSolver<kNumJoints, 0, kMaxRows>;
  using SlackSolver = qp::DenseQpSolver<kMaxSlackVars, 0, kMaxSlackRows>;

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
    int cbf_rows = 0;           // barrier rows in the QP (pairs within the activation distance)
    double cbf_max_slack = 0.0; // m/s^2, slack CBF: the largest slack (> 0: a row was relaxed)
    bool torque_projected = false;  // kAllMethods, not CBF: the acceleration was projected onto the torque box
    int saturated_joints = 0;   // joints whose torque was clamped to the effort limit (by more than 1e-6 of it)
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
        !ok(config.cbf.a2) || !ok(config.cbf_regularisation) || !(config.cbf_activation_distance > 0.0) ||
        std::isnan(config.cbf_activation_distance) || !ok(config.cbf_slack.linear) ||
        !(config.cbf_slack.quadratic > 0.0) || !std::isfinite(config.cbf_slack.quadratic))
      return false;
    wbc::WbcConfig w = config.wbc;
    w.kinematic_swing_foot_task = false;  // joint position targets are not used: torque control
    if (!wbc_.setConfig(w)) return false;
    config_ = config;
    config_.wbc = w;
    solver_.setSettings(config_.qp);
    slack_solver_.setSettings(config_.qp);
    return true;
  }
  [[nodiscard]] const FixedBaseCollisionConfig& config() const { return config_; }

  void reset() {
    solver_.resetWarmStart();
    slack_solver_.resetWarmStart();
    infeasible_ticks_ = 0;
    failed_ticks_ = 0;
    relaxed_ticks_ = 0;
  }

  // d: Wbc::computeModel for the current state (kinematics, M, b, g, feet).
  void update(const Data& d, const Command& cmd, Output& out);

  // Ticks since reset() whose CBF-QP was infeasible / failed otherwise (fell back to qdd_nom).
  [[nodiscard]] std::int64_t infeasibleTicks() const { return infeasible_ticks_; }
  [[nodiscard]] std::int64_t failedTicks() const { return failed_ticks_; }
  // Ticks since reset() whose slack CBF relaxed at least one row (the hard QP would have been infeasible, or its
  // multipliers exceeded the linear penalty).
  [[nodiscard]] std::int64_t relaxedTicks() const { return relaxed_ticks_; }
  // Introspection for tests and benchmarks.
  [[nodiscard]] const JointVector& nominalAcceleration() const { return qdd_nom_; }
  [[nodiscard]] const Wbc& wholeBodyController() const { return wbc_; }
  [[nodiscard]] const typename Solver::Problem& cbfProblem() const { return problem_; }
  [[nodiscard]] const Solver& cbfSolver() const { return solver_; }
  [[nodiscard]] const typename SlackSolver::Problem& slackCbfProblem() const { return slack_problem_; }
  [[nodiscard]] const SlackSolver& slackCbfSolver() const { return slack_solver_; }
  [[nodiscard]] const typename SlackSolver::VarVector& slackCbfSolution() const { return slack_x_; }
  // The pair of barrier row k of the last CBF tick (rows are built only for pairs within the activation distance).
  [[nodiscard]] int cbfRowPair(int row) const { return cbf_row_pair_[static_cast<std::size_t>(row)]; }
  [[nodiscard]] int cbfRowCount() const { return cbf_row_count_; }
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

  // Every pair's distance; the Jacobians and curvature only for pairs closer than `range` (the method's
  // activation distance: beyond it they are not used, and skipping them is what lets a method's cost follow the
  // number of close pairs, as the RMP's does in the WBC). A skipped pair's task has its distance and nothing else.
  void evaluatePairs(const Data& d, const Command& cmd, Status& st, double range) {
    for (int i = 0; i < cmd.num_pairs; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const int a = cmd.pairs[ui].capsule_a;
      const int b = cmd.pairs[ui].capsule_b;
      geometry_[ui] = geometry::capsuleDistance(worldCapsule<Robot>(d, a), worldCapsule<Robot>(d, b));
      rmp::DistanceTaskState<kNv>& t = tasks_[ui];
      if (geometry_[ui].distance < range) {
        evaluateCapsulePairTaskAt<Robot>(d, a, b, config_.wbc.collision.include_normal_rate, geometry_[ui], t);
      } else {
        t.x = geometry_[ui].distance;
        t.xd = 0.0;
        t.J.setZero();
        t.jdot_qdot = 0.0;
      }
      st.min_distance = std::min(st.min_distance, t.x);
    }
  }

  template <class Block>
  void apf(const Data& d, const Command& cmd, const Block& Ajj, Status& st) {
    evaluatePairs(d, cmd, st, config_.apf.range);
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

  // The QP's Hessian over the joint accelerations: the RMP root metric's joint block (the WBC's own cost).
  void jointMetric(JointMatrix& H) const {
    H = wbc_.rootRmp().M.template bottomRightCorner<kNumJoints, kNumJoints>();
    const double reg = config_.cbf_regularisation * H.diagonal().cwiseAbs().maxCoeff();
    H.diagonal().array() += reg;
  }

  // -tau_max <= A_jj qdd + n <= tau_max as rows A x >= b, written from `row` on in the first kNumJoints columns.
  template <class Block, class RowMatrix, class RowVector>
  int torqueRows(const Block& Ajj, int row, RowMatrix& A_in, RowVector& b_in) const {
    for (int j = 0; j < kNumJoints; ++j, row += 2) {
      A_in.row(row).template head<kNumJoints>() = Ajj.row(j);
      b_in(row) = -effort_limit_[j] - nonlinear_[j];
      A_in.row(row + 1).template head<kNumJoints>() = -Ajj.row(j);
      b_in(row + 1) = nonlinear_[j] - effort_limit_[j];
    }
    return row;
  }

  // The barrier rows' pairs: those within the activation distance.
  void selectCbfRows(const Command& cmd) {
    cbf_row_count_ = 0;
    for (int i = 0; i < cmd.num_pairs; ++i)
      if (tasks_[static_cast<std::size_t>(i)].x < config_.cbf_activation_distance)
        cbf_row_pair_[static_cast<std::size_t>(cbf_row_count_++)] = i;
  }

  void countQpFailure(qp::QpStatus status, Status& st, Output& out) {
    if (status == qp::QpStatus::kInfeasible) {
      ++infeasible_ticks_;
      st.result = Result::kCbfInfeasible;
    } else {
      ++failed_ticks_;
      st.result = Result::kCbfFailed;
    }
    out.qdd = qdd_nom_;
  }

  template <class Block>
  void cbf(const Data& d, const Command& cmd, const Block& Ajj, Status& st, Output& out) {
    evaluatePairs(d, cmd, st, config_.cbf_activation_distance);
    selectCbfRows(cmd);
    st.cbf_rows = cbf_row_count_;
    if (config_.cbf_slack.enabled) {
      slackCbf(Ajj, st, out);
      return;
    }
    problem_.num_vars = kNumJoints;
    problem_.num_eq = 0;
    jointMetric(H_);
    problem_.H = H_;
    problem_.g.noalias() = -(problem_.H * qdd_nom_);
    int row = 0;
    for (; row < cbf_row_count_; ++row) {
      const auto& t = tasks_[static_cast<std::size_t>(cbf_row_pair_[static_cast<std::size_t>(row)])];
      problem_.A_in.row(row) = t.J.template tail<kNumJoints>();
      problem_.b_in(row) = cbfLowerBound(t.x, t.xd, t.jdot_qdot, config_.cbf);
    }
    if (config_.torque_limits != TorqueLimitMode::kNone) row = torqueRows(Ajj, row, problem_.A_in, problem_.b_in);
    problem_.num_ineq = row;
    st.qp = solver_.solve(problem_, x_);
    st.qp_iterations = solver_.info().iterations;
    if (st.qp != qp::QpStatus::kOptimal) {
      countQpFailure(st.qp, st, out);
      return;
    }
    out.qdd = x_;
    for (int k = 0; k < cbf_row_count_; ++k) {
      if (solver_.isInequalityActive(k)) ++st.active_pairs;
      const auto& t = tasks_[static_cast<std::size_t>(cbf_row_pair_[static_cast<std::size_t>(k)])];
      const double hdd = t.J.template tail<kNumJoints>().dot(x_) + t.jdot_qdot;
      st.cbf_min_residual = std::min(st.cbf_min_residual, cbfResidual(t.x, t.xd, hdd, config_.cbf));
    }
  }

  // Variables (qdd, s_0..s_{m-1}); rows: barrier k  [J_k, e_k] >= b_k, slack k  [0, e_k] >= 0, then the torques.
  template <class Block>
  void slackCbf(const Block& Ajj, Status& st, Output& out) {
    const int m = cbf_row_count_;
    const int n = kNumJoints + m;
    auto& p = slack_problem_;
    p.num_vars = n;
    p.num_eq = 0;
    jointMetric(H_);
    p.H.topLeftCorner(n, n).setZero();
    p.H.template topLeftCorner<kNumJoints, kNumJoints>() = H_;
    p.H.diagonal().segment(kNumJoints, m).setConstant(config_.cbf_slack.quadratic);
    p.g.template head<kNumJoints>().noalias() = -(H_ * qdd_nom_);
    p.g.segment(kNumJoints, m).setConstant(config_.cbf_slack.linear);
    const int rows = 2 * m + (config_.torque_limits != TorqueLimitMode::kNone ? 2 * kNumJoints : 0);
    p.A_in.topLeftCorner(rows, n).setZero();
    for (int k = 0; k < m; ++k) {
      const auto& t = tasks_[static_cast<std::size_t>(cbf_row_pair_[static_cast<std::size_t>(k)])];
      p.A_in.row(k).template head<kNumJoints>() = t.J.template tail<kNumJoints>();
      p.A_in(k, kNumJoints + k) = 1.0;
      p.b_in(k) = cbfLowerBound(t.x, t.xd, t.jdot_qdot, config_.cbf);
      p.A_in(m + k, kNumJoints + k) = 1.0;
      p.b_in(m + k) = 0.0;
    }
    int row = 2 * m;
    if (config_.torque_limits != TorqueLimitMode::kNone) row = torqueRows(Ajj, row, p.A_in, p.b_in);
    p.num_ineq = row;
    st.qp = slack_solver_.solve(p, slack_x_);
    st.qp_iterations = slack_solver_.info().iterations;
    if (st.qp != qp::QpStatus::kOptimal) {
      countQpFailure(st.qp, st, out);
      return;
    }
    out.qdd = slack_x_.template head<kNumJoints>();
    for (int k = 0; k < m; ++k) {
      if (slack_solver_.isInequalityActive(k)) ++st.active_pairs;
      st.cbf_max_slack = std::max(st.cbf_max_slack, slack_x_[kNumJoints + k]);
      const auto& t = tasks_[static_cast<std::size_t>(cbf_row_pair_[static_cast<std::size_t>(k)])];
      const double hdd = t.J.template tail<kNumJoints>().dot(out.qdd) + t.jdot_qdot;
      st.cbf_min_residual = std::min(st.cbf_min_residual, cbfResidual(t.x, t.xd, hdd, config_.cbf));
    }
    // A slack this small is the solver's tolerance, not a relaxation.
    if (st.cbf_max_slack > 1e-9 * (1.0 + p.b_in.head(m).cwiseAbs().maxCoeff())) ++relaxed_ticks_;
  }

  // kAllMethods for none, APF and RMP: the closest acceleration (in the method's metric) whose torques are within
  // the limits; skipped when the torques already are (then it is the identity).
  template <class Block>
  void projectOntoTorqueBox(const Block& Ajj, Status& st, Output& out) {
    JointVector tau = Ajj * out.qdd + nonlinear_;
    bool inside = true;
    for (int j = 0; j < kNumJoints; ++j) inside = inside && std::abs(tau[j]) <= effort_limit_[j];
    if (inside) return;
    problem_.num_vars = kNumJoints;
    problem_.num_eq = 0;
    jointMetric(H_);
    problem_.H = H_;
    problem_.g.noalias() = -(problem_.H * out.qdd);
    problem_.num_ineq = torqueRows(Ajj, 0, problem_.A_in, problem_.b_in);
    const qp::QpStatus status = solver_.solve(problem_, x_);
    st.qp = status;
    st.qp_iterations = solver_.info().iterations;
    if (status != qp::QpStatus::kOptimal) return;  // the torques are clamped afterwards, as without limits
    out.qdd = x_;
    st.torque_projected = true;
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
  typename SlackSolver::Problem slack_problem_{};
  SlackSolver slack_solver_{};
  typename SlackSolver::VarVector slack_x_ = SlackSolver::VarVector::Zero();
  JointMatrix H_ = JointMatrix::Zero();
  std::array<int, static_cast<std::size_t>(kMaxPairs)> cbf_row_pair_{};
  int cbf_row_count_ = 0;
  std::int64_t infeasible_ticks_ = 0;
  std::int64_t failed_ticks_ = 0;
  std::int64_t relaxed_ticks_ = 0;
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
    case CollisionMethod::kNone: evaluatePairs(d, cmd, st, -std::numeric_limits<double>::infinity()); break;
    case CollisionMethod::kRmp:
      st.active_pairs = wbc_out_.status.active_collision_pairs;
      st.min_distance = wbc_out_.status.min_collision_distance;
      break;
    case CollisionMethod::kApf: apf(d, cmd, Ajj, st); break;
    case CollisionMethod::kCbf: cbf(d, cmd, Ajj, st, out); break;
  }
  if (config_.torque_limits == TorqueLimitMode::kAllMethods && config_.method != CollisionMethod::kCbf) {
    if (!tau_extra_.isZero(0.0)) {
      // The APF's witness forces as the acceleration they cause, so that the projection sees them.
      out.qdd += Ajj_llt_.solve(tau_extra_);
      tau_extra_.setZero();
    }
    projectOntoTorqueBox(Ajj, st, out);
  }

  out.tau.noalias() = Ajj * out.qdd;
  out.tau += nonlinear_ + tau_extra_;
  for (int j = 0; j < kNumJoints; ++j) {
    const double lim = effort_limit_[j];
    // Counted as saturated only beyond the QP's tolerance: a torque row met to 1e-9 is not a clamp.
    if (std::abs(out.tau[j]) > lim * (1.0 + 1e-6)) ++st.saturated_joints;
    out.tau[j] = std::clamp(out.tau[j], -lim, lim);
  }
  if (!out.tau.allFinite() || !out.qdd.allFinite()) {
    safeOutput(out);
    st.result = Result::kNonFinite;
  }
}

}  // namespace rmpwbc::collision
