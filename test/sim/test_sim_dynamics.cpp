// The simulator's dynamics against the generated model: free floating (no gravity, no contacts, no joint
// friction, no limits), random state and joint torques, one short ODE step. ODE's velocity change over the step
// divided by h must equal the model's vdot = M^-1 (S^T tau - bias), in the model's coordinates (body-frame base
// twist, joint rates).
//
// Error budget: ODE's step is semi-implicit Euler with an implicit gyroscopic term per body, so (v+ - v-) / h
// equals vdot(t) up to O(h |v|^2) terms; with h = 1e-6 s and |v| ~ 1 these are ~1e-6 of |vdot| ~ 10-1000. We
// compare with a tolerance of 1e-4 relative to |vdot| plus 1e-6 absolute. Rotor inertia: the world adds the
// reflected rotor inertia as a joint-space term exactly as the model does (ode_world.hpp), so M is compared as
// generated; with the rotor term switched off ODE must match M minus diag(gear^2 I_rotor) instead.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "rmpwbc/robots/pat_model.hpp"
#include "sim_host/world/sim_world.hpp"

namespace rmpwbc::sim {
namespace {

using Pat = robots::Pat;
using World = SimWorld<7, 10, 4, 2>;
static_assert(std::is_same_v<World::Description, Pat::DescriptionType>);

struct Sample {
  Pat::ConfigVector q;
  Pat::TangentVector v;
  Pat::JointVector tau;
};

Sample randomSample(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sample s;
  // One draw per statement (test/lint/check_random_draws.sh), in GCC's former order for a constructor's
  // arguments: last first.
  const double rz = u(rng);
  const double ry = u(rng);
  const double rx = u(rng);
  const double rw = u(rng);
  Eigen::Quaterniond r(rw, rx, ry, rz);
  r.normalize();
  s.q[2] = 1.0 + u(rng);
  s.q[1] = u(rng);
  s.q[0] = u(rng);
  s.q.segment<4>(3) = r.coeffs();
  for (int j = 0; j < 6; ++j) {
    const auto& b = Pat::kDescription.bodies[j + 1];
    const double mid = 0.5 * (b.position_lower + b.position_upper);
    const double half = 0.4 * (b.position_upper - b.position_lower);
    s.q[7 + j] = std::clamp(mid + half * u(rng), -2.5, 2.5);
  }
  for (int i = 0; i < Pat::kNv; ++i) s.v[i] = u(rng);
  for (int j = 0; j < 6; ++j) s.tau[j] = 3.0 * u(rng);
  return s;
}

WorldSettings freeFloating(double h, bool rotor_inertia) {
  WorldSettings ws;
  ws.time_step = h;
  ws.gravity.setZero();
  ws.ground = false;
  ws.joint_limits = false;
  ws.joint_friction = false;
  ws.rotor_inertia = rotor_inertia;
  return ws;
}

Pat::TangentVector modelAcceleration(Pat::Data& data, const Pat::ConfigVector& q, const Pat::TangentVector& v,
                                     const Pat::JointVector& tau, bool rotor_inertia) {
  Pat::updateKinematics(data, q, v);
  Pat::computeMassMatrix(data);
  Pat::computeBias(data);
  Pat::MassMatrix m = data.mass_matrix;
  if (!rotor_inertia) {
    for (int j = 0; j < 6; ++j) m(6 + j, 6 + j) -= Pat::kReflectedRotorInertia[j];
  }
  Pat::TangentVector rhs = -data.bias;
  rhs.tail<6>() += tau;
  return m.ldlt().solve(rhs);
}

// Part 1, the mass matrix: from rest (v = 0, so bias = 0) one step gives vdot = M^-1 S^T tau to 1e-5, up to
// rounding and the world CFM (1e-10 / h): from rest ODE's velocity update is exact, whatever h.
void checkMassMatrix(bool rotor_inertia, std::uint64_t seed) {
  const WorldSettings ws = freeFloating(1e-3, rotor_inertia);  // CFM/h negligible; no h error from rest
  World world(Pat::kDescription, ws);
  std::mt19937_64 rng(seed);
  Pat::Data data;
  for (int trial = 0; trial < 40; ++trial) {
    Sample s = randomSample(rng);
    s.v.setZero();
    world.setState(s.q, s.v);
    world.setJointTorques(s.tau);
    world.step();
    Pat::ConfigVector q1;
    Pat::TangentVector v1;
    world.getState(q1, v1);
    const Pat::TangentVector vdot_ode = (v1 - s.v) / ws.time_step;
    const Pat::TangentVector vdot_model = modelAcceleration(data, s.q, s.v, s.tau, rotor_inertia);
    EXPECT_LT((vdot_ode - vdot_model).norm(), 1e-5 * vdot_model.norm())
        << "seed " << seed << " trial " << trial << " rotor " << rotor_inertia << "\node:   "
        << vdot_ode.transpose() << "\nmodel: " << vdot_model.transpose();
  }
}

TEST(SimDynamics, FromRestAccelerationsMatchTheModelWithRotorInertia) { checkMassMatrix(true, 101); }
TEST(SimDynamics, FromRestWithoutRotorTermOdeMatchesTheModelMinusReflectedInertia) { checkMassMatrix(false, 202); }

// Part 2, the velocity terms. One ODE step does not give the bias exactly: ODE enforces its joints at the
// velocity level (J(q_k) v_{k+1} = ERP correction), which drops the centripetal J-dot v part of the constraint
// forces within the step and restores it through the drift correction over the next steps. So we compare motion
// over a short horizon instead: 30 ms of free-floating motion under constant random torques, ODE at step h
// against the model's vdot = M^-1 (S^T tau - bias) integrated with RK4 at 1e-5 s. The ODE error must be small
// (< 2 % of the velocity change at h = 1e-5) and shrink with h (first order: 10x smaller h, >= 5x smaller error).
struct Motion {
  Pat::ConfigVector q;
  Pat::TangentVector v;
};

Motion integrateModel(const Sample& s, double duration, double dt) {
  Pat::Data data;
  Motion m{s.q, s.v};
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i < n; ++i) {
    Pat::ConfigVector q2, q3, q4;
    const Pat::TangentVector k1v = modelAcceleration(data, m.q, m.v, s.tau, true);
    const Pat::TangentVector k1q = m.v;
    Pat::integrate(m.q, k1q, 0.5 * dt, q2);
    const Pat::TangentVector k2q = m.v + 0.5 * dt * k1v;
    const Pat::TangentVector k2v = modelAcceleration(data, q2, k2q, s.tau, true);
    Pat::integrate(m.q, k2q, 0.5 * dt, q3);
    const Pat::TangentVector k3q = m.v + 0.5 * dt * k2v;
    const Pat::TangentVector k3v = modelAcceleration(data, q3, k3q, s.tau, true);
    Pat::integrate(m.q, k3q, dt, q4);
    const Pat::TangentVector k4q = m.v + dt * k3v;
    const Pat::TangentVector k4v = modelAcceleration(data, q4, k4q, s.tau, true);
    Pat::ConfigVector q_next;
    Pat::integrate(m.q, (k1q + 2.0 * k2q + 2.0 * k3q + k4q) / 6.0, dt, q_next);
    m.v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    m.q = q_next;
  }
  return m;
}

Motion integrateOde(const Sample& s, double duration, double h) {
  World world(Pat::kDescription, freeFloating(h, true));
  world.setState(s.q, s.v);
  world.setJointTorques(s.tau);
  const int n = static_cast<int>(std::lround(duration / h));
  for (int i = 0; i < n; ++i) world.step();
  Motion m;
  world.getState(m.q, m.v);
  return m;
}

TEST(SimDynamics, FreeFloatingMotionWithVelocityTermsConvergesToTheModel) {
  const std::uint64_t seed = 303;
  std::mt19937_64 rng(seed);
  const double duration = 0.03;
  for (int trial = 0; trial < 4; ++trial) {
    const Sample s = randomSample(rng);
    const Motion ref = integrateModel(s, duration, 1e-5);
    const Motion coarse = integrateOde(s, duration, 1e-4);
    const Motion fine = integrateOde(s, duration, 1e-5);
    const double dv = (ref.v - s.v).norm();
    const double err_coarse = (coarse.v - ref.v).norm();
    const double err_fine = (fine.v - ref.v).norm();
    Pat::TangentVector dq;
    Pat::difference(ref.q, fine.q, dq);
    EXPECT_LT(err_fine, 0.02 * dv) << "seed " << seed << " trial " << trial << " dv " << dv;
    EXPECT_LT(err_fine, err_coarse / 5.0) << "seed " << seed << " trial " << trial;
    EXPECT_LT(dq.norm(), 1e-3) << "seed " << seed << " trial " << trial;
    std::printf("trial %d: |dv| %.3g, ODE error h=1e-4: %.3g, h=1e-5: %.3g, config error %.3g\n", trial, dv,
                err_coarse, err_fine, dq.norm());
  }
}

TEST(SimDynamics, DescriptionTotalMassMatchesBodies) {
  double m = 0.0;
  for (const auto& b : Pat::kDescription.bodies) m += b.mass;
  EXPECT_NEAR(m, Pat::kDescription.total_mass, 1e-12);
}

}  // namespace
}  // namespace rmpwbc::sim
