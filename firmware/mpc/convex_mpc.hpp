// Convex model-predictive control of the single rigid body with point-foot forces (after Di Carlo et al., IROS
// 2018), for the biped: 3-D force per foot in contact, no foot torques.
//
//   x = [rpy, p, omega_world, v] (12),  x_{k+1} = A x_k + B_k u_k + d   (yaw-linearised, exact zero-order hold)
//   minimise  sum_{k=1..N} |x_k - x_ref_k|^2_L + sum_{k=0..N-1} |u_k - u_ref_k|^2_K
//   s.t.      friction pyramids |f_x|, |f_y| <= mu f_z and f_min <= f_z <= f_max per foot in contact
//
// Condensed: the states are eliminated (x = F x0 + G u), only forces are decision variables, and the forces of
// feet in swing at a horizon step are not variables at all (the contact schedule decides), so the QP has
// 3 x (number of in-contact foot-steps) variables. H and g are built with backward recursions (no dense G), see
// README.md. Solved with qp::DenseQpSolver, warm-started from the previous active set.
//
// Allocation-free after construction. The object is large (the QP and the solver are fixed at the maximum size,
// about 1 MB for 20 steps): construct it once at start-up (heap or static), never on a real-time stack.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <Eigen/LU>        // inverse
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/gait/gait_types.hpp"
#include "firmware/mpc/srb_types.hpp"
#include "firmware/qp/dense_qp_solver.hpp"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#endif

namespace rmpwbc::mpc {

struct MpcParameters {
  bool enabled = true;    // false: no MPC, zero desired forces (the lab's public code walked on TVR + WBIC alone)
  double dt = 0.03;       // s, horizon step
  int horizon_steps = 20; // steps (20 x 30 ms = one 0.6 s gait period); <= the compile-time capacity
  double friction = 0.7;  // (-), pyramid |f_t| <= mu f_z per tangential axis (WBIC's contact friction)
  // Weights on the state error, order [roll pitch yaw (1/rad^2), x y z (1/m^2), omega (s^2/rad^2), v (s^2/m^2)].
  // No weight on the horizontal position and little on the horizontal velocity, on purpose: a point-foot biped
  // moves its CoM by stepping (TVR), and forces that fight the pendulum tilt the body instead (tuned on the SRB
  // simulation of test/mpc; see README.md). The MPC keeps height and attitude and shifts the load between feet.
  StateVector state_weights = (StateVector() << 50.0, 50.0, 5.0, 0.0, 0.0, 200.0, 1.0, 1.0, 0.5, 0.1, 0.1, 5.0)
                                  .finished();
  Eigen::Vector3d force_weights = Eigen::Vector3d::Constant(1e-4);  // 1/N^2, on (u - u_ref)
  // u_ref: zero tangential force and the weight m g shared among the feet in contact in proportion to their force
  // upper bounds (so standing still at the reference is exactly optimal). false: u_ref = 0 (Di Carlo).
  bool regularize_to_gravity_share = true;
  double min_contact_force_bound = 1e-6;  // N, a foot whose upper bound is below this is treated as in swing
  int max_qp_iterations = 400;
  bool warm_start = true;
};

enum class MpcConfigError : std::uint8_t {
  kNone,
  kNonFinite,
  kBadTimeStep,
  kBadHorizon,
  kBadFriction,
  kBadWeights,
  kBadMass,
  kBadInertia,
  kBadGravity,
  kBadIterations,
};

constexpr const char* toString(MpcConfigError e) {
  switch (e) {
    case MpcConfigError::kNone: return "ok";
    case MpcConfigError::kNonFinite: return "an MPC or SRB parameter is NaN or infinite";
    case MpcConfigError::kBadTimeStep: return "dt must be > 0";
    case MpcConfigError::kBadHorizon: return "horizon_steps must be in [1, compile-time horizon]";
    case MpcConfigError::kBadFriction: return "friction must be > 0";
    case MpcConfigError::kBadWeights: return "state weights must be >= 0 and force weights > 0";
    case MpcConfigError::kBadMass: return "mass must be > 0";
    case MpcConfigError::kBadInertia: return "inertia must be symmetric positive definite";
    case MpcConfigError::kBadGravity: return "gravity must be > 0";
    case MpcConfigError::kBadIterations: return "max_qp_iterations must be >= 1";
  }
  return "unknown";
}

enum class MpcStatus : std::uint8_t {
  kOk,
  kDisabled,      // MPC switched off: forces are zero by design
  kInvalidInput,  // non-finite state/footholds, or a schedule whose dt/length does not match: fallback forces
  kSolverFailed,  // the QP did not return kOptimal (see qp_status): fallback forces
};

constexpr const char* toString(MpcStatus s) {
  switch (s) {
    case MpcStatus::kOk: return "ok";
    case MpcStatus::kDisabled: return "disabled";
    case MpcStatus::kInvalidInput: return "invalid input";
    case MpcStatus::kSolverFailed: return "solver failed";
  }
  return "unknown";
}

template <int kHorizon>
struct MpcOutput {
  MpcStatus status = MpcStatus::kDisabled;
  qp::QpStatus qp_status = qp::QpStatus::kInvalidInput;
  // Ground reaction force on the robot at each foot for the current tick (world frame, N); zero in swing.
  // When status is kInvalidInput or kSolverFailed these are the fallback: the gravity share clipped to the bounds.
  std::array<Eigen::Vector3d, kNumFeet> forces{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool forces_from_mpc = false;  // true only for kOk
  std::array<StateVector, kHorizon> predicted_states{};  // x_1 .. x_N (with the returned forces)
  int num_steps = 0;
  int num_variables = 0;
  int num_constraints = 0;
  int qp_iterations = 0;
  bool warm_started = false;
  double objective = 0.0;
};

template <int kHorizon>
class ConvexMpc {
 public:
  static_assert(kHorizon >= 1, "horizon must have at least one step");
  static constexpr int kForceSize = 3;
  static constexpr int kConstraintsPerForce = 6;
  static constexpr int kMaxVars = kForceSize * kNumFeet * kHorizon;
  static constexpr int kMaxIneq = kConstraintsPerForce * kNumFeet * kHorizon;
  using Solver = qp::DenseQpSolver<kMaxVars, 0, kMaxIneq>;
  using Problem = qp::QpProblem<kMaxVars, 0, kMaxIneq>;
  using Schedule = gait::ContactSchedule<kHorizon>;
  using Output = MpcOutput<kHorizon>;
  using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;
  using InputMatrix = Eigen::Matrix<double, kStateSize, kForceSize * kNumFeet>;

  ConvexMpc() {
    MpcParameters p;
    p.horizon_steps = kHorizon;
    setParameters(p, SrbParameters{});
  }

  [[nodiscard]] static MpcConfigError validate(const MpcParameters& p, const SrbParameters& srb) {
    if (!std::isfinite(p.dt) || !std::isfinite(p.friction) || !p.state_weights.allFinite() ||
        !p.force_weights.allFinite() || !std::isfinite(p.min_contact_force_bound) || !std::isfinite(srb.mass) ||
        !srb.inertia.allFinite() || !std::isfinite(srb.gravity)) {
      return MpcConfigError::kNonFinite;
    }
    if (!(p.dt > 0.0)) return MpcConfigError::kBadTimeStep;
    if (p.horizon_steps < 1 || p.horizon_steps > kHorizon) return MpcConfigError::kBadHorizon;
    if (!(p.friction > 0.0)) return MpcConfigError::kBadFriction;
    if ((p.state_weights.array() < 0.0).any() || !(p.force_weights.array() > 0.0).all()) {
      return MpcConfigError::kBadWeights;
    }
    if (!(srb.mass > 0.0)) return MpcConfigError::kBadMass;
    if ((srb.inertia - srb.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * srb.inertia.cwiseAbs().maxCoeff() ||
        Eigen::LLT<Eigen::Matrix3d>(srb.inertia).info() != Eigen::Success) {
      return MpcConfigError::kBadInertia;
    }
    if (!(srb.gravity > 0.0)) return MpcConfigError::kBadGravity;
    if (p.max_qp_iterations < 1) return MpcConfigError::kBadIterations;
    return MpcConfigError::kNone;
  }

  // Start-up configuration; keeps the previous set and returns the reason on error.
  MpcConfigError setParameters(const MpcParameters& p, const SrbParameters& srb) {
    const MpcConfigError error = validate(p, srb);
    if (error != MpcConfigError::kNone) return error;
    parameters_ = p;
    srb_ = srb;
    qp::QpSettings settings = solver_.settings();
    settings.max_iterations = p.max_qp_iterations;
    settings.warm_start = p.warm_start;
    solver_.setSettings(settings);
    solver_.resetWarmStart();
    return MpcConfigError::kNone;
  }
  [[nodiscard]] const MpcParameters& parameters() const { return parameters_; }
  [[nodiscard]] const SrbParameters& srbParameters() const { return srb_; }

  // Forgets the warm start.
  void reset() { solver_.resetWarmStart(); }

  // One MPC solve. `schedule` must have dt == parameters().dt and at least horizon_steps steps, starting now.
  MpcStatus update(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                   const MpcFootholds& footholds, Output& out);

  [[nodiscard]] const qp::QpInfo& qpInfo() const { return solver_.info(); }
  // The last QP, for logging and benchmarks.
  [[nodiscard]] const Problem& qpProblem() const { return problem_; }

 private:
  static Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    return s;
  }

  bool inputValid(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                  const MpcFootholds& footholds) const;
  void buildModel(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                  const MpcFootholds& footholds);
  void buildQp();
  void fallback(const Schedule& schedule, Output& out) const;

  MpcParameters parameters_{};
  SrbParameters srb_{};

  // Model over the horizon.
  int n_ = 0;  // steps in use
  std::array<StateMatrix, kHorizon> A_{};  // A_k: x_k -> x_{k+1}
  std::array<InputMatrix, kHorizon> B_{};
  std::array<StateVector, kHorizon> d_{};
  StateVector x0_ = StateVector::Zero();
  std::array<StateVector, kHorizon + 1> free_{};  // free response x_k with u = 0, k = 0..N
  std::array<StateVector, kHorizon + 1> ref_{};   // reference x_ref_k, k = 0..N
  std::array<Eigen::Matrix<double, 6, 1>, kHorizon> u_ref_{};
  std::array<std::array<int, kNumFeet>, kHorizon> var_index_{};  // first variable of (step, foot) or -1
  std::array<std::array<double, kNumFeet>, kHorizon> f_min_{};
  std::array<std::array<double, kNumFeet>, kHorizon> f_max_{};
  std::array<StateMatrix, kHorizon> S_{};
  std::array<StateVector, kHorizon> lambda_{};
  InputMatrix W_ = InputMatrix::Zero();

  Problem problem_{};
  std::array<int, kMaxIneq> row_force_{};  // first column of the force each written inequality row refers to
  int written_rows_ = 0;
  Solver solver_{};
  Eigen::Matrix<double, kMaxVars, 1> solution_ = Eigen::Matrix<double, kMaxVars, 1>::Zero();
};

template <int kHorizon>
bool ConvexMpc<kHorizon>::inputValid(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                                     const MpcFootholds& footholds) const {
  if (!state.position.allFinite() || !state.rpy.allFinite() || !state.angular_velocity.allFinite() ||
      !state.linear_velocity.allFinite()) {
    return false;
  }
  if (!command.position.allFinite() || !command.velocity.allFinite() || !std::isfinite(command.height) ||
      !std::isfinite(command.yaw) || !std::isfinite(command.yaw_rate)) {
    return false;
  }
  if (schedule.num_steps < parameters_.horizon_steps ||
      !(std::abs(schedule.dt - parameters_.dt) <= 1e-9 * parameters_.dt)) {
    return false;
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    if (!footholds.current[fi].allFinite()) return false;
    if (footholds.num_planned[fi] < 0 || footholds.num_planned[fi] > kMaxPlannedFootholds) return false;
    for (int k = 0; k < footholds.num_planned[fi]; ++k) {
      if (!footholds.planned[fi][static_cast<std::size_t>(k)].allFinite()) return false;
    }
  }
  for (int k = 0; k < parameters_.horizon_steps; ++k) {
    for (const auto& foot : schedule.steps[static_cast<std::size_t>(k)]) {
      if (!std::isfinite(foot.max_normal_force) || !std::isfinite(foot.min_normal_force)) return false;
    }
  }
  return true;
}

template <int kHorizon>
void ConvexMpc<kHorizon>::buildModel(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                                     const MpcFootholds& footholds) {
  const double dt = parameters_.dt;
  const double m = srb_.mass;
  const double yaw = state.rpy.z();
  const double cy = std::cos(yaw);
  const double sy = std::sin(yaw);
  Eigen::Matrix3d rz;
  rz << cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d inertia_world = rz * srb_.inertia * rz.transpose();
  const Eigen::Matrix3d inertia_world_inv = inertia_world.inverse();
  const Eigen::Vector3d gravity(0.0, 0.0, -srb_.gravity);

  // Continuous A_c maps omega -> rpy rates (Rz^T, small roll/pitch) and v -> p; without the lever-arm term below
  // A_c^2 = 0 and the zero-order hold is exact with A = I + A_c dt and B = (I dt + A_c dt^2 / 2) B_c.
  StateMatrix a_base = StateMatrix::Identity();
  a_base.template block<3, 3>(0, 6) = dt * rz.transpose();
  a_base.template block<3, 3>(3, 9) = dt * Eigen::Matrix3d::Identity();
  StateVector d_base = StateVector::Zero();
  d_base.template segment<3>(3) = 0.5 * dt * dt * gravity;
  d_base.template segment<3>(9) = dt * gravity;

  x0_.template segment<3>(0) = state.rpy;
  x0_.template segment<3>(3) = state.position;
  x0_.template segment<3>(6) = state.angular_velocity;
  x0_.template segment<3>(9) = state.linear_velocity;

  // Reference: yaw unwrapped next to the current yaw, turning at the yaw rate; the velocity turns with it (a body-
  // frame command held over the horizon), v(t) = Rz(w t) v0, and the position is its exact integral
  // p(t) = p0 + [[S, -C], [C, S]] v0 with S = sin(w t) / w, C = (1 - cos(w t)) / w (S = t, C = 0 without turning).
  const double yaw_error = std::remainder(command.yaw - yaw, 2.0 * 3.14159265358979323846);
  const double w = command.yaw_rate;
  for (int k = 0; k <= n_; ++k) {
    const double t = dt * k;
    StateVector& r = ref_[static_cast<std::size_t>(k)];
    r.setZero();
    r(2) = yaw + yaw_error + w * t;
    const double c = std::cos(w * t);
    const double s = std::sin(w * t);
    const double integral_s = w == 0.0 ? t : s / w;
    const double integral_c = w == 0.0 ? 0.0 : (1.0 - c) / w;
    const Eigen::Vector2d& v0 = command.velocity;
    r(3) = command.position.x() + integral_s * v0.x() - integral_c * v0.y();
    r(4) = command.position.y() + integral_c * v0.x() + integral_s * v0.y();
    r(5) = command.height;
    r(8) = w;
    r(9) = c * v0.x() - s * v0.y();
    r(10) = s * v0.x() + c * v0.y();
  }

  int num_vars = 0;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    // Lever arms from the CoM: the measured one now, the reference one later.
    const Eigen::Vector3d com = k == 0 ? state.position : Eigen::Vector3d(ref_[ku].template segment<3>(3));
    double bound_sum = 0.0;
    for (int f = 0; f < kNumFeet; ++f) {
      const auto& s = schedule.steps[ku][static_cast<std::size_t>(f)];
      if (s.in_contact && s.max_normal_force > parameters_.min_contact_force_bound) bound_sum += s.max_normal_force;
    }
    B_[ku].setZero();
    u_ref_[ku].setZero();
    Eigen::Vector2d share_z = Eigen::Vector2d::Zero();
    for (int f = 0; f < kNumFeet; ++f) {
      const auto fu = static_cast<std::size_t>(f);
      const auto& s = schedule.steps[ku][fu];
      const bool active = s.in_contact && s.max_normal_force > parameters_.min_contact_force_bound;
      var_index_[ku][fu] = active ? num_vars : -1;
      f_max_[ku][fu] = active ? s.max_normal_force : 0.0;
      f_min_[ku][fu] = active ? std::clamp(s.min_normal_force, 0.0, s.max_normal_force) : 0.0;
      if (!active) continue;
      num_vars += kForceSize;
      const Eigen::Vector3d lever = footholds.at(f, s.touchdowns_ahead) - com;
      const Eigen::Matrix3d angular = inertia_world_inv * skew(lever);  // omega_dot per unit force
      auto b = B_[ku].template middleCols<3>(3 * f);
      b.template block<3, 3>(0, 0) = 0.5 * dt * dt * rz.transpose() * angular;
      b.template block<3, 3>(3, 0) = (0.5 * dt * dt / m) * Eigen::Matrix3d::Identity();
      b.template block<3, 3>(6, 0) = dt * angular;
      b.template block<3, 3>(9, 0) = (dt / m) * Eigen::Matrix3d::Identity();
      // The gravity share: the regularisation target, and the force the lever-arm term is linearised about.
      const double share = std::clamp(m * srb_.gravity * s.max_normal_force / bound_sum, f_min_[ku][fu],
                                      f_max_[ku][fu]);
      share_z(f) = share;
      if (parameters_.regularize_to_gravity_share) u_ref_[ku](3 * f + 2) = share;
    }
    // Lever-arm sensitivity: torque = sum (foot - p) x f is bilinear; linearised about (c_k, f_share) it adds
    // f_share x (p - c_k). This is the toppling torque of a CoM off the support line, without which the model
    // cannot see that a point-foot biped falls (standard Di Carlo models drop it; a quadruped hardly needs it).
    const Eigen::Vector3d total_share(0.0, 0.0, share_z.sum());
    StateMatrix& a = A_[ku];
    a = a_base;
    a.template block<3, 3>(6, 3) = dt * inertia_world_inv * skew(total_share);
    StateVector& d = d_[ku];
    d = d_base;
    d.template segment<3>(6) = -dt * inertia_world_inv * total_share.cross(com);
  }
  problem_.num_vars = num_vars;

  free_[0] = x0_;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    free_[ku + 1] = A_[ku] * free_[ku] + d_[ku];
  }
}

template <int kHorizon>
void ConvexMpc<kHorizon>::buildQp() {
  const int nv = problem_.num_vars;
  const auto L = parameters_.state_weights.asDiagonal();
  // With Phi(m, k) = A_{m-1} ... A_k:  S_k = sum_{m > k} Phi(m, k+1)^T L Phi(m, k+1) (S_{N-1} = L,
  // S_k = L + A_{k+1}^T S_{k+1} A_{k+1}), lambda_k = sum_{m > k} Phi(m, k+1)^T L e_m, e_m = free_m - ref_m.
  S_[static_cast<std::size_t>(n_ - 1)] = StateMatrix(L);
  lambda_[static_cast<std::size_t>(n_ - 1)] =
      L * (free_[static_cast<std::size_t>(n_)] - ref_[static_cast<std::size_t>(n_)]);
  for (int k = n_ - 2; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    S_[ku] = A_[ku + 1].transpose() * S_[ku + 1] * A_[ku + 1];
    S_[ku] += StateMatrix(L);
    lambda_[ku] = A_[ku + 1].transpose() * lambda_[ku + 1];
    lambda_[ku] += L * (free_[ku + 1] - ref_[ku + 1]);
  }

  auto H = problem_.H.topLeftCorner(nv, nv);
  // Every entry of the used block is written below (all pairs of active foot-steps), so no clearing is needed.
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (var_index_[ku][0] < 0 && var_index_[ku][1] < 0) continue;
    // Gradient block: B_k^T lambda_k - K u_ref_k.
    const Eigen::Matrix<double, 6, 1> gk = B_[ku].transpose() * lambda_[ku];
    // Hessian column blocks H_jk = B_j^T Phi(k+1, j+1)^T S_k B_k for j <= k (W <- A_j^T W walks j down).
    W_.noalias() = S_[ku] * B_[ku];
    for (int j = k; j >= 0; --j) {
      const auto ju = static_cast<std::size_t>(j);
      if (var_index_[ju][0] >= 0 || var_index_[ju][1] >= 0) {
        const Eigen::Matrix<double, 6, 6> block = B_[ju].transpose() * W_;
        for (int a = 0; a < kNumFeet; ++a) {
          const int row = var_index_[ju][static_cast<std::size_t>(a)];
          if (row < 0) continue;
          for (int b = 0; b < kNumFeet; ++b) {
            const int col = var_index_[ku][static_cast<std::size_t>(b)];
            if (col < 0) continue;
            const Eigen::Matrix3d sub = block.template block<3, 3>(3 * a, 3 * b);
            H.template block<3, 3>(row, col) = sub;
            H.template block<3, 3>(col, row) = sub.transpose();
          }
        }
      }
      if (j > 0) {
        // W <- A_j^T W = W + E_j^T W with A_j = I + E_j, whose only blocks are rpy <- omega, p <- v and the
        // lever-arm term omega <- p (all products use the W from before the update).
        const StateMatrix& a = A_[ju];
        const Eigen::Matrix<double, 3, 6> rows_p = W_.template middleRows<3>(3);
        const Eigen::Matrix<double, 3, 6> rows_omega = W_.template middleRows<3>(6);
        W_.template middleRows<3>(3).noalias() += a.template block<3, 3>(6, 3).transpose() * rows_omega;
        W_.template middleRows<3>(6).noalias() += a.template block<3, 3>(0, 6).transpose() * W_.template topRows<3>();
        W_.template middleRows<3>(9).noalias() += a.template block<3, 3>(3, 9).transpose() * rows_p;
      }
    }
    for (int b = 0; b < kNumFeet; ++b) {
      const int col = var_index_[ku][static_cast<std::size_t>(b)];
      if (col < 0) continue;
      for (int c = 0; c < kForceSize; ++c) {
        const double weight = parameters_.force_weights(c);
        H(col + c, col + c) += weight;
        problem_.g(col + c) = gk(3 * b + c) - weight * u_ref_[ku](3 * b + c);
      }
    }
  }
  // The off-diagonal blocks are mirrored exactly; the diagonal 3x3 blocks come from one product and are symmetric
  // to rounding, well inside the solver's symmetry check (it reads the lower triangle).

  // Inequalities, six per active force: f_z >= f_min, -f_z >= -f_max, mu f_z -+ f_x >= 0, mu f_z -+ f_y >= 0.
  const int ni = 2 * nv;
  problem_.num_ineq = ni;
  // Clear only what the last update wrote (each row has its nonzeros in the three columns of one force); clearing
  // the whole used block would touch up to 225 KiB per tick.
  for (int r = 0; r < written_rows_; ++r) {
    problem_.A_in.row(r).template segment<3>(row_force_[static_cast<std::size_t>(r)]).setZero();
  }
  const double mu = parameters_.friction;
  int row = 0;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    for (int f = 0; f < kNumFeet; ++f) {
      const auto fu = static_cast<std::size_t>(f);
      const int v = var_index_[ku][fu];
      if (v < 0) continue;
      auto& A = problem_.A_in;
      auto& b = problem_.b_in;
      for (int r = 0; r < kConstraintsPerForce; ++r) row_force_[static_cast<std::size_t>(row + r)] = v;
      A(row, v + 2) = 1.0;
      b(row++) = f_min_[ku][fu];
      A(row, v + 2) = -1.0;
      b(row++) = -f_max_[ku][fu];
      A(row, v + 2) = mu;
      A(row, v) = -1.0;
      b(row++) = 0.0;
      A(row, v + 2) = mu;
      A(row, v) = 1.0;
      b(row++) = 0.0;
      A(row, v + 2) = mu;
      A(row, v + 1) = -1.0;
      b(row++) = 0.0;
      A(row, v + 2) = mu;
      A(row, v + 1) = 1.0;
      b(row++) = 0.0;
    }
  }
  written_rows_ = row;
  problem_.num_eq = 0;
}

template <int kHorizon>
void ConvexMpc<kHorizon>::fallback(const Schedule& schedule, Output& out) const {
  // Gravity share by the current upper bounds, clipped to the bounds; zero for feet in swing.
  double bound_sum = 0.0;
  for (const auto& s : schedule.steps[0]) {
    if (s.in_contact && std::isfinite(s.max_normal_force) && s.max_normal_force > 0.0) bound_sum += s.max_normal_force;
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const auto& s = schedule.steps[0][static_cast<std::size_t>(f)];
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    if (schedule.num_steps > 0 && s.in_contact && bound_sum > 0.0 && std::isfinite(s.max_normal_force) &&
        s.max_normal_force > 0.0) {
      const double lo = std::isfinite(s.min_normal_force) ? std::clamp(s.min_normal_force, 0.0, s.max_normal_force)
                                                           : 0.0;
      force.z() = std::clamp(srb_.mass * srb_.gravity * s.max_normal_force / bound_sum, lo, s.max_normal_force);
    }
    out.forces[static_cast<std::size_t>(f)] = force;
  }
  out.forces_from_mpc = false;
}

template <int kHorizon>
MpcStatus ConvexMpc<kHorizon>::update(const SrbState& state, const MpcCommand& command, const Schedule& schedule,
                                      const MpcFootholds& footholds, Output& out) {
  out.num_steps = 0;
  out.num_variables = 0;
  out.num_constraints = 0;
  out.qp_iterations = 0;
  out.warm_started = false;
  out.objective = 0.0;
  if (!parameters_.enabled) {
    out.status = MpcStatus::kDisabled;
    out.forces = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    out.forces_from_mpc = false;
    return out.status;
  }
  if (!inputValid(state, command, schedule, footholds)) {
    out.status = MpcStatus::kInvalidInput;
    fallback(schedule, out);
    return out.status;
  }
  n_ = parameters_.horizon_steps;
  buildModel(state, command, schedule, footholds);
  out.num_steps = n_;
  const int nv = problem_.num_vars;
  if (nv == 0) {
    // Nothing can push (both feet in swing over the whole horizon): ballistic prediction, zero forces.
    out.status = MpcStatus::kOk;
    out.qp_status = qp::QpStatus::kOptimal;
    out.forces = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    out.forces_from_mpc = true;
    for (int k = 0; k < n_; ++k) {
      out.predicted_states[static_cast<std::size_t>(k)] = free_[static_cast<std::size_t>(k + 1)];
    }
    return out.status;
  }
  buildQp();
  out.num_variables = nv;
  out.num_constraints = problem_.num_ineq;
  const qp::QpStatus qp_status = solver_.solve(problem_, solution_);
  out.qp_status = qp_status;
  out.qp_iterations = solver_.info().iterations;
  out.warm_started = solver_.info().warm_started;
  if (qp_status != qp::QpStatus::kOptimal) {
    out.status = MpcStatus::kSolverFailed;
    fallback(schedule, out);
    return out.status;
  }
  out.objective = solver_.info().objective;
  for (int f = 0; f < kNumFeet; ++f) {
    const int v = var_index_[0][static_cast<std::size_t>(f)];
    out.forces[static_cast<std::size_t>(f)] =
        v >= 0 ? Eigen::Vector3d(solution_.template segment<3>(v)) : Eigen::Vector3d::Zero();
  }
  StateVector x = x0_;
  for (int k = 0; k < n_; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero();
    for (int f = 0; f < kNumFeet; ++f) {
      const int v = var_index_[ku][static_cast<std::size_t>(f)];
      if (v >= 0) u.template segment<3>(3 * f) = solution_.template segment<3>(v);
    }
    x = A_[ku] * x + B_[ku] * u + d_[ku];
    out.predicted_states[ku] = x;
  }
  out.forces_from_mpc = true;
  out.status = MpcStatus::kOk;
  return out.status;
}

// The horizon capacity of the locomotion controller (BipedLocomotionController's kMpcHorizon), its MPC thread and
// the tests, compiled once in convex_mpc.cpp: update() and the QP behind it are most of a unit's compile time.
inline constexpr int kDefaultHorizon = 20;
extern template class ConvexMpc<kDefaultHorizon>;

}  // namespace rmpwbc::mpc

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
