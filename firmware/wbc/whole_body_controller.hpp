// One whole-body-control tick for any generated robot model (template <class Robot>, docs/model-api.md):
//
//   1. task hierarchy by dynamically consistent null-space projection: contacts (stacked) first, then the
//      configured tasks (default body orientation, body position)  -> qdd_k, N_k
//   2. RMPflow for the swing leg(s): an attractor RMP per swing foot and a collision RMP per capsule pair, pulled
//      back to the configuration space                            -> (f, M)
//   3. the paper's projected root pullback                        -> qdd_cmd = qdd_k + N_k M_rmp^+ f_rmp
//   4. WBIC QP (relaxed base acceleration and reaction forces, friction pyramids, normal-force bounds) and inverse
//      dynamics                                                    -> qdd, fr, tau
//   5. kinematics-level WBC (ordinary pseudo-inverse recursion on delta q and qdot)  -> joint q_des, qd_des
//
// Preconditions on `data`: Robot::updateKinematics, computeMassMatrix, computeBias, computeGravity and
// computeFootKinematics have been called for the current state (computeModel() does exactly that).
// update() allocates nothing, throws nothing, and has no loop whose count is not bounded at compile time.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "firmware/geometry/capsule_distance.hpp"
#include "firmware/rmp/attractor_rmp.hpp"
#include "firmware/rmp/collision_rmp_set.hpp"
#include "firmware/rmp/distance_task_map.hpp"
#include "firmware/rmp/rmp.hpp"
#include "firmware/wbc/null_space_projection.hpp"
#include "firmware/wbc/projected_rmp_pullback.hpp"
#include "firmware/wbc/robot_tasks.hpp"
#include "firmware/wbc/task.hpp"
#include "firmware/wbc/wbc_config.hpp"
#include "firmware/wbc/wbic.hpp"

namespace rmpwbc::wbc {

template <class Robot, int kMaxCollisionPairs>
class WholeBodyController {
 public:
  static constexpr int kNv = Robot::kNv;
  static constexpr int kNumJoints = Robot::kNumJoints;
  static constexpr int kNumFeet = Robot::kNumFeet;
  static constexpr int kMaxContactRows = 3 * kNumFeet;
  static constexpr int kMaxLevelRows = std::max(kMaxTaskRows, kMaxContactRows);
  using Data = typename Robot::Data;
  using TangentVector = Eigen::Matrix<double, kNv, 1>;
  using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
  using MassMatrix = Eigen::Matrix<double, kNv, kNv>;
  using WbicType = Wbic<kNv, kNumFeet>;
  using Projection = NullSpaceProjection<kNv, kMaxLevelRows>;

  // Indices into Robot::kDescription.capsules. Put the capsule on the moving (swing) leg first by convention; the
  // distance and its RMP are symmetric in the pair anyway.
  struct CapsulePair {
    int capsule_a = 0;
    int capsule_b = 0;
  };

  struct Command {
    std::array<bool, kNumFeet> in_contact{};
    std::array<Eigen::Vector3d, kNumFeet> reaction_force_mpc{};  // world frame, N; used for feet in contact
    std::array<double, kNumFeet> normal_force_min{};             // N, per contact (ramped by the gait)
    std::array<double, kNumFeet> normal_force_max{};
    OrientationReference body_orientation{};
    PointReference body_position{};
    std::array<PointReference, kNumFeet> swing_foot{};  // used for feet not in contact
    std::array<CapsulePair, static_cast<std::size_t>(kMaxCollisionPairs)> collision_pairs{};
    int num_collision_pairs = 0;
  };

  enum class Result { kOk, kInvalidCommand, kSingularMassMatrix, kQpFailed, kNonFinite };

  struct Status {
    Result result = Result::kInvalidCommand;
    int num_contacts = 0;
    int contact_rank = 0;                                   // realisable contact rows
    std::array<int, kMaxHierarchyLevels> task_rank{};       // realisable dimension of each level
    std::array<int, kMaxHierarchyLevels> task_rows{};
    int rmp_rank = 0;                                       // directions steered by the RMPs (rank of M_rmp)
    int active_collision_pairs = 0;                         // pairs with a non-zero metric this tick
    double min_collision_distance = 0.0;                    // m, over the commanded pairs (inf if none)
    WbicStatus wbic = WbicStatus::kInvalidInput;
    qp::QpStatus qp = qp::QpStatus::kInvalidInput;
    int qp_iterations = 0;
    double floating_base_residual = 0.0;  // |S_f (A qdd + b + g - Jc^T fr)|_inf
    bool joint_step_clipped = false;       // kinematics level: some |q_des - q| hit max_joint_position_step
  };

  struct Output {
    TangentVector qdd_cmd = TangentVector::Zero();  // hierarchy + projected RMPs
    TangentVector qdd = TangentVector::Zero();      // after WBIC's floating-base relaxation
    std::array<Eigen::Vector3d, kNumFeet> reaction_force{};  // world frame; zero for swing feet
    JointVector tau = JointVector::Zero();
    JointVector q_des = JointVector::Zero();
    JointVector qd_des = JointVector::Zero();
    Status status{};
  };

  explicit WholeBodyController(const WbcConfig& config = {}) { setConfig(config); }

  // Start-up / between ticks. Validates the hierarchy size; returns false (and keeps the old config) if invalid.
  bool setConfig(const WbcConfig& config) {
    if (config.hierarchy_size < 0 || config.hierarchy_size > kMaxHierarchyLevels) return false;
    config_ = config;
    custom_count_ = 0;
    projection_.setPseudoInverseSettings(config_.task_pinv);
    kinematic_projection_.setPseudoInverseSettings(config_.kinematic_pinv);
    return true;
  }
  [[nodiscard]] const WbcConfig& config() const { return config_; }
  // The WBIC QP solver's settings (Wbic::setQpSettings): between ticks, no allocation.
  void setQpSettings(const qp::QpSettings& settings) { wbic_.setQpSettings(settings); }
  [[nodiscard]] const qp::QpSettings& qpSettings() const { return wbic_.qpSettings(); }

  // Replaces the configured built-in hierarchy by user tasks (start-up). The pointers must outlive the controller
  // and are not deep-copied by copying it. Pass count 0 to return to config().hierarchy.
  bool setCustomHierarchy(const std::array<const TaskSource<Robot>*, kMaxHierarchyLevels>& tasks, int count) {
    if (count < 0 || count > kMaxHierarchyLevels) return false;
    for (int i = 0; i < count; ++i)
      if (tasks[static_cast<std::size_t>(i)] == nullptr) return false;
    custom_tasks_ = tasks;
    custom_count_ = count;
    return true;
  }

  // A command with the configured normal-force bounds and all feet in contact.
  [[nodiscard]] Command defaultCommand() const {
    Command c;
    c.in_contact.fill(true);
    c.normal_force_min.fill(config_.normal_force_min);
    c.normal_force_max.fill(config_.normal_force_max);
    for (auto& f : c.reaction_force_mpc) f.setZero();
    return c;
  }

  // Everything update() needs from the model.
  static void computeModel(Data& d, const typename Robot::ConfigVector& q, const TangentVector& v) {
    Robot::updateKinematics(d, q, v);
    Robot::computeMassMatrix(d);
    Robot::computeBias(d);
    Robot::computeGravity(d);
    Robot::computeFootKinematics(d);
  }

  void update(const Data& d, const Command& cmd, Output& out);

  // Introspection for tests, logging and benchmarks.
  [[nodiscard]] const TangentVector& hierarchyAcceleration() const { return qdd_k_; }
  [[nodiscard]] const MassMatrix& hierarchyNullSpace() const { return projection_.nullSpace(); }
  [[nodiscard]] const rmp::NaturalRmp<kNv>& rootRmp() const { return root_; }
  [[nodiscard]] const rmp::CollisionRmpSet<kNv, kMaxCollisionPairs>& collisionSet() const { return collision_set_; }
  [[nodiscard]] const TaskState<kNv>& taskState(int level) const { return task_states_[static_cast<std::size_t>(level)]; }
  [[nodiscard]] const typename WbicType::ContactJacobian& contactJacobian() const { return Jc_; }
  [[nodiscard]] const typename WbicType::ForceVector& contactJdotQdot() const { return jc_dot_qdot_; }
  [[nodiscard]] const typename WbicType::Output& wbicOutput() const { return wbic_out_; }
  [[nodiscard]] const TangentVector& kinematicDeltaQ() const { return delta_q_; }    // before joint-step clipping
  [[nodiscard]] const TangentVector& kinematicQdot() const { return qdot_cmd_; }

 private:
  [[nodiscard]] int hierarchySize() const { return custom_count_ > 0 ? custom_count_ : config_.hierarchy_size; }

  const TaskSource<Robot>& task(int i) {
    const auto ui = static_cast<std::size_t>(i);
    if (custom_count_ > 0) return *custom_tasks_[ui];
    switch (config_.hierarchy[ui]) {
      case HierarchyTask::kBodyOrientation: return orientation_task_;
      case HierarchyTask::kBodyPosition: return position_task_;
    }
    return orientation_task_;
  }

  bool validCommand(const Command& cmd) const {
    if (cmd.num_collision_pairs < 0 || cmd.num_collision_pairs > kMaxCollisionPairs) return false;
    for (int i = 0; i < cmd.num_collision_pairs; ++i) {
      const CapsulePair& p = cmd.collision_pairs[static_cast<std::size_t>(i)];
      if (p.capsule_a < 0 || p.capsule_a >= Robot::kNumCapsules || p.capsule_b < 0 ||
          p.capsule_b >= Robot::kNumCapsules || p.capsule_a == p.capsule_b)
        return false;
    }
    for (int f = 0; f < kNumFeet; ++f) {
      const auto uf = static_cast<std::size_t>(f);
      if (cmd.in_contact[uf] && (!cmd.reaction_force_mpc[uf].allFinite() || !std::isfinite(cmd.normal_force_min[uf]) ||
                                 !std::isfinite(cmd.normal_force_max[uf])))
        return false;
      if (!cmd.in_contact[uf] && !(cmd.swing_foot[uf].position.allFinite() && cmd.swing_foot[uf].velocity.allFinite() &&
                                   cmd.swing_foot[uf].acceleration.allFinite()))
        return false;
    }
    return cmd.body_orientation.rotation.allFinite() && cmd.body_orientation.angular_velocity.allFinite() &&
           cmd.body_orientation.angular_acceleration.allFinite() && cmd.body_position.position.allFinite() &&
           cmd.body_position.velocity.allFinite() && cmd.body_position.acceleration.allFinite();
  }

  // Holds the joints where they are, with zero feed-forward: what the supervisor's damping mode expects.
  void safeOutput(const Data& d, Output& out) const {
    out.qdd_cmd.setZero();
    out.qdd.setZero();
    out.tau.setZero();
    for (auto& f : out.reaction_force) f.setZero();
    out.q_des = d.q.template tail<kNumJoints>();
    out.qd_des.setZero();
  }

  void stackContacts(const Data& d, const Command& cmd, Status& st);

  static geometry::Capsule worldCapsule(const Data& d, int index) {
    const auto& c = Robot::kDescription.capsules[static_cast<std::size_t>(index)];
    const auto b = static_cast<std::size_t>(c.body);
    const Eigen::Vector3d p0(c.p0[0], c.p0[1], c.p0[2]), p1(c.p1[0], c.p1[1], c.p1[2]);
    return {d.body_position[b] + d.body_rotation[b] * p0, d.body_position[b] + d.body_rotation[b] * p1, c.radius};
  }

  void collisionLeaves(const Data& d, const Command& cmd, Status& st);

  void kinematicLevel(const Data& d, const Command& cmd, Status& st, Output& out);

  WbcConfig config_{};
  BodyOrientationTask<Robot> orientation_task_{};
  BodyPositionTask<Robot> position_task_{};
  std::array<const TaskSource<Robot>*, kMaxHierarchyLevels> custom_tasks_{};
  int custom_count_ = 0;

  // Workspace (all fixed size or fixed maximum size).
  Eigen::LLT<MassMatrix> A_llt_;
  MassMatrix A_inv_ = MassMatrix::Identity();
  Eigen::LLT<Eigen::Matrix<double, kNumJoints, kNumJoints>> joint_llt_;  // attractor_metric_fixed_base only
  MassMatrix A_fixed_inv_ = MassMatrix::Zero();
  TangentVector nonlinear_ = TangentVector::Zero();
  std::array<int, kNumFeet> contact_feet_{};
  typename WbicType::ContactJacobian Jc_;
  typename WbicType::ForceVector jc_dot_qdot_;
  typename WbicType::ForceVector fr_mpc_;
  Projection projection_;
  Projection kinematic_projection_;
  TangentVector qdd_k_ = TangentVector::Zero();
  std::array<TaskState<kNv>, kMaxHierarchyLevels> task_states_{};
  rmp::NaturalRmp<kNv> root_{};
  rmp::CollisionRmpSet<kNv, kMaxCollisionPairs> collision_set_{};
  WbicType wbic_{};
  typename WbicType::Output wbic_out_{};
  TangentVector delta_q_ = TangentVector::Zero();
  TangentVector qdot_cmd_ = TangentVector::Zero();
};

// The per-tick work, outside the class so that an explicit instantiation declaration (extern template) keeps
// other translation units from compiling it again (firmware/control/pat_whole_body_controller.hpp).

template <class Robot, int kMaxCollisionPairs>
void WholeBodyController<Robot, kMaxCollisionPairs>::update(const Data& d, const Command& cmd, Output& out) {
  Status& st = out.status;
  st = Status{};
  if (!validCommand(cmd)) {
    safeOutput(d, out);
    st.result = Result::kInvalidCommand;
    return;
  }
  const MassMatrix& A = d.mass_matrix;
  nonlinear_ = d.bias + d.gravity;
  A_llt_.compute(A);
  if (A_llt_.info() != Eigen::Success) {
    safeOutput(d, out);
    st.result = Result::kSingularMassMatrix;
    return;
  }
  A_inv_.setIdentity();
  A_llt_.solveInPlace(A_inv_);

  // 1. Contacts, then the hierarchy.
  stackContacts(d, cmd, st);
  projection_.reset(A_inv_);
  qdd_k_.setZero();
  if (st.num_contacts > 0) {
    st.contact_rank = projection_.addLevel(Jc_);
    projection_.apply(Jc_, -jc_dot_qdot_, qdd_k_);
  }
  const int levels = hierarchySize();
  for (int i = 0; i < levels; ++i) {
    TaskState<kNv>& t = task_states_[static_cast<std::size_t>(i)];
    task(i).evaluate(d, t);
    st.task_rows[static_cast<std::size_t>(i)] = t.rows();
    st.task_rank[static_cast<std::size_t>(i)] = projection_.addLevel(t.J);
    projection_.apply(t.J, t.xdd_cmd - t.jdot_qdot, qdd_k_);
  }

  // 2. RMP tree for the swing feet and the capsule pairs.
  root_.setZero();
  // The attractors' metric inverse inertia: floating base (default) or the welded base's joint block.
  const MassMatrix* metric_A_inv = &A_inv_;
  if (config_.attractor_metric_fixed_base) {
    joint_llt_.compute(A.template bottomRightCorner<kNumJoints, kNumJoints>());
    A_fixed_inv_.setZero();
    auto joint_block = A_fixed_inv_.template bottomRightCorner<kNumJoints, kNumJoints>();
    joint_block.setIdentity();
    joint_llt_.solveInPlace(joint_block);
    metric_A_inv = &A_fixed_inv_;
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const auto uf = static_cast<std::size_t>(f);
    if (cmd.in_contact[uf]) continue;
    rmp::AttractorRmpParams<3> params;
    params.kp = config_.swing_foot.kp;
    params.kd = config_.swing_foot.kd;
    params.metric_scale = config_.swing_attractor_metric_scale;
    params.lambda_inverse = config_.rmp_pinv;
    rmp::AttractorReference<3> ref{cmd.swing_foot[uf].position, cmd.swing_foot[uf].velocity,
                                   cmd.swing_foot[uf].acceleration};
    const Eigen::Vector3d xd = d.foot_jacobian[uf] * d.v;
    rmp::NaturalRmp<3> leaf;
    Eigen::Vector3d a;
    rmp::evaluateAttractorRmp<3, kNv>(d.foot_position[uf], xd, ref, params, d.foot_jacobian[uf], *metric_A_inv, leaf,
                                      a);
    rmp::pullbackAdd(leaf, d.foot_jacobian[uf], d.foot_jdot_qdot[uf], root_);
  }
  collisionLeaves(d, cmd, st);
  collision_set_.evaluateAndPullback(config_.collision, root_);
  for (int i = 0; i < collision_set_.activeCount(); ++i)
    if (collision_set_.entry(i).rmp.metric > 0.0) ++st.active_collision_pairs;

  // 3. Projected root pullback. Skipped (exactly, not approximately) when the hierarchy leaves no freedom
  // (its realised ranks add up to nv, so N_k = 0: double support with both body tasks on Pat) or when no RMP
  // has a metric: both make the 12 x 12 eigen-decomposition pointless.
  int realised = st.contact_rank;
  for (int i = 0; i < levels; ++i) realised += st.task_rank[static_cast<std::size_t>(i)];
  if (realised >= kNv || root_.M.isZero(0.0)) {
    out.qdd_cmd = qdd_k_;
    st.rmp_rank = 0;
  } else {
    st.rmp_rank =
        projectedRmpPullback<kNv>(qdd_k_, projection_.nullSpace(), root_, config_.rmp_pinv, out.qdd_cmd).rank;
  }

  // 4. WBIC and inverse dynamics.
  typename WbicType::Input in;
  in.A = &A;
  in.nonlinear = &nonlinear_;
  in.qdd_cmd = &out.qdd_cmd;
  in.Jc = &Jc_;
  in.fr_mpc = &fr_mpc_;
  in.weights = config_.wbic;
  for (int i = 0; i < st.num_contacts; ++i) {
    const auto f = static_cast<std::size_t>(contact_feet_[static_cast<std::size_t>(i)]);
    in.limits[static_cast<std::size_t>(i)] = {config_.friction_coefficient, cmd.normal_force_min[f],
                                              cmd.normal_force_max[f]};
  }
  wbic_.solve(in, wbic_out_);
  st.wbic = wbic_out_.status;
  st.qp = wbic_out_.qp_status;
  st.qp_iterations = wbic_out_.qp_iterations;
  st.floating_base_residual = wbic_out_.floating_base_residual;
  out.qdd = wbic_out_.qdd;
  out.tau = wbic_out_.tau;
  for (auto& f : out.reaction_force) f.setZero();
  for (int i = 0; i < st.num_contacts; ++i) {
    out.reaction_force[static_cast<std::size_t>(contact_feet_[static_cast<std::size_t>(i)])] =
        wbic_out_.fr.template segment<3>(3 * i);
  }

  // 5. Kinematics level: same priorities with the ordinary pseudo-inverse, on delta q and qdot.
  kinematicLevel(d, cmd, st, out);

  st.result = Result::kOk;
  if (st.wbic == WbicStatus::kQpFailed) st.result = Result::kQpFailed;
  if (!out.qdd.allFinite() || !out.tau.allFinite() || !out.q_des.allFinite() || !out.qd_des.allFinite()) {
    safeOutput(d, out);
    st.result = Result::kNonFinite;
  }
}

template <class Robot, int kMaxCollisionPairs>
void WholeBodyController<Robot, kMaxCollisionPairs>::stackContacts(const Data& d, const Command& cmd, Status& st) {
  int nc = 0;
  for (int f = 0; f < kNumFeet; ++f)
    if (cmd.in_contact[static_cast<std::size_t>(f)]) contact_feet_[static_cast<std::size_t>(nc++)] = f;
  st.num_contacts = nc;
  Jc_.resize(3 * nc, kNv);
  jc_dot_qdot_.resize(3 * nc);
  fr_mpc_.resize(3 * nc);
  for (int i = 0; i < nc; ++i) {
    const auto f = static_cast<std::size_t>(contact_feet_[static_cast<std::size_t>(i)]);
    Jc_.template middleRows<3>(3 * i) = d.foot_jacobian[f];
    jc_dot_qdot_.template segment<3>(3 * i) = d.foot_jdot_qdot[f];
    fr_mpc_.template segment<3>(3 * i) = cmd.reaction_force_mpc[f];
  }
  // The orientation and position tasks read their references from the command.
  orientation_task_.reference = cmd.body_orientation;
  orientation_task_.gains = config_.body_orientation;
  position_task_.reference = cmd.body_position;
  position_task_.gains = config_.body_position;
}

template <class Robot, int kMaxCollisionPairs>
void WholeBodyController<Robot, kMaxCollisionPairs>::collisionLeaves(const Data& d, const Command& cmd, Status& st) {
  collision_set_.clear();
  st.min_collision_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < cmd.num_collision_pairs; ++i) {
    const CapsulePair& pair = cmd.collision_pairs[static_cast<std::size_t>(i)];
    const geometry::Capsule ca = worldCapsule(d, pair.capsule_a);
    const geometry::Capsule cb = worldCapsule(d, pair.capsule_b);
    const geometry::CapsuleDistance cd = geometry::capsuleDistance(ca, cb);
    st.min_collision_distance = std::min(st.min_collision_distance, cd.distance);
    auto* entry = collision_set_.add();
    if (cd.distance > config_.collision.r) {
      // Beyond r the metric is zero: record the distance for logging, skip the Jacobians.
      entry->task.x = cd.distance;
      entry->task.xd = 0.0;
      entry->task.J.setZero();
      entry->task.jdot_qdot = 0.0;
      continue;
    }
    const int body_a = Robot::kDescription.capsules[static_cast<std::size_t>(pair.capsule_a)].body;
    const int body_b = Robot::kDescription.capsules[static_cast<std::size_t>(pair.capsule_b)].body;
    typename Robot::PointJacobian Ja, Jb;
    Eigen::Vector3d aa, ab;
    Robot::pointJacobian(d, body_a, cd.axis_a, Ja);
    Robot::pointJacobian(d, body_b, cd.axis_b, Jb);
    Robot::pointJdotQdot(d, body_a, cd.axis_a, aa);
    Robot::pointJdotQdot(d, body_b, cd.axis_b, ab);
    rmp::evaluateDistanceTaskMap<kNv>(cd, Ja, Jb, aa, ab, d.v, config_.collision.include_normal_rate, entry->task);
  }
}

template <class Robot, int kMaxCollisionPairs>
void WholeBodyController<Robot, kMaxCollisionPairs>::kinematicLevel(const Data& d, const Command& cmd, Status& st,
                                                                     Output& out) {
  kinematic_projection_.reset(MassMatrix::Identity());
  delta_q_.setZero();
  qdot_cmd_.setZero();
  if (st.num_contacts > 0) kinematic_projection_.addLevel(Jc_);  // contacts stay put: targets 0
  const int levels = hierarchySize();
  for (int i = 0; i < levels; ++i) {
    const TaskState<kNv>& t = task_states_[static_cast<std::size_t>(i)];
    kinematic_projection_.addLevel(t.J);
    kinematic_projection_.apply(t.J, t.position_error, delta_q_);
    kinematic_projection_.apply(t.J, t.velocity_des, qdot_cmd_);
  }
  if (config_.kinematic_swing_foot_task) {
    for (int f = 0; f < kNumFeet; ++f) {
      const auto uf = static_cast<std::size_t>(f);
      if (cmd.in_contact[uf]) continue;
      const Eigen::Matrix<double, 3, kNv>& J = d.foot_jacobian[uf];
      kinematic_projection_.addLevel(J);
      const Eigen::Vector3d e = cmd.swing_foot[uf].position - d.foot_position[uf];
      kinematic_projection_.apply(J, e, delta_q_);
      kinematic_projection_.apply(J, cmd.swing_foot[uf].velocity, qdot_cmd_);
    }
  }
  const double lim = config_.max_joint_position_step;
  JointVector step = delta_q_.template tail<kNumJoints>();
  if (step.cwiseAbs().maxCoeff() > lim) {
    st.joint_step_clipped = true;
    step = step.cwiseMax(-lim).cwiseMin(lim);
  }
  out.q_des = d.q.template tail<kNumJoints>() + step;
  out.qd_des = qdot_cmd_.template tail<kNumJoints>();
}

}  // namespace rmpwbc::wbc
