#include "sim_host/experiments/self_collision/mc_collision_scaling.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "firmware/collision/capsule_pair_task.hpp"

namespace rmpwbc::sim::mc {
namespace {

// The closest approach (m) of any two of the robot's real capsules over one cycle of `m` (50 states).
double closestApproach(const Manoeuvre& m) {
  const auto pairs = collisionPairs();
  double closest = std::numeric_limits<double>::infinity();
  Robot::ConfigVector q;
  Robot::TangentVector v;
  Robot::Data d;
  for (int k = 0; k < 50; ++k) {
    manoeuvreState(m, m.period * k / 50.0, q, v);
    Robot::updateKinematics(d, q, v);
    for (const auto& [a, b] : pairs)
      closest = std::min(closest, geometry::capsuleDistance(collision::worldCapsule<Robot>(d, a),
                                                            collision::worldCapsule<Robot>(d, b)).distance);
  }
  return closest;
}

bool adjacent(int a, int b) {
  const auto& desc = ScalingRobot::kDescription;
  const int ba = desc.capsules[static_cast<std::size_t>(a)].body;
  const int bb = desc.capsules[static_cast<std::size_t>(b)].body;
  return ba == bb || desc.bodies[static_cast<std::size_t>(ba)].parent == bb ||
         desc.bodies[static_cast<std::size_t>(bb)].parent == ba;
}

// The leg a body belongs to: the child of the base it hangs from.
int legOf(int body) {
  const auto& desc = ScalingRobot::kDescription;
  while (desc.bodies[static_cast<std::size_t>(body)].parent > 0) body = desc.bodies[static_cast<std::size_t>(body)].parent;
  return body;
}

}  // namespace

Manoeuvre closeManoeuvre(double clearance) {
  const Manoeuvre base;
  double lo = 0.0, hi = 1.0;  // amplitude scale: at 0 the feet rest at their circles' centres, at 1 they overlap
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    Manoeuvre m = base;
    m.ax *= mid;
    m.ay *= mid;
    (closestApproach(m) > clearance ? lo : hi) = mid;
  }
  Manoeuvre m = base;
  m.ax *= lo;
  m.ay *= lo;
  return m;
}

ScalingTrajectory scalingTrajectory(double duration) {
  ScalingTrajectory t;
  t.manoeuvre = closeManoeuvre();
  const auto ticks = static_cast<int>(std::lround(duration / t.control_period));
  const Eigen::Matrix3d Rw = weldedRotation();
  std::array<wbc::PointReference, kNumFeet> body{};
  for (int k = 0; k < ticks; ++k) {
    const double time = k * t.control_period;
    Robot::ConfigVector q;
    Robot::TangentVector v;
    manoeuvreState(t.manoeuvre, time, q, v);
    manoeuvreFeet(Manoeuvre{}, time, body);  // the targets go through the other leg: the pairs are pushed together
    std::array<wbc::PointReference, kNumFeet> world{};
    for (std::size_t f = 0; f < world.size(); ++f)
      world[f] = {Rw * body[f].position, Rw * body[f].velocity, Rw * body[f].acceleration};
    t.q.push_back(q);
    t.v.push_back(v);
    t.feet.push_back(world);
  }
  // Every pair of capsules on different legs, ranked by its ticks within the activation distance.
  std::vector<std::pair<int, int>> all;
  for (int a = 0; a < ScalingRobot::kNumCapsules; ++a)
    for (int b = a + 1; b < ScalingRobot::kNumCapsules; ++b) {
      const auto& desc = ScalingRobot::kDescription;
      if (adjacent(a, b) || legOf(desc.capsules[static_cast<std::size_t>(a)].body) ==
                                legOf(desc.capsules[static_cast<std::size_t>(b)].body))
        continue;
      all.emplace_back(a, b);
    }
  std::vector<int> within(all.size(), 0);
  Robot::Data d;
  for (int k = 0; k < ticks; ++k) {
    Robot::updateKinematics(d, t.q[static_cast<std::size_t>(k)], t.v[static_cast<std::size_t>(k)]);
    for (std::size_t p = 0; p < all.size(); ++p)
      if (geometry::capsuleDistance(collision::worldCapsule<ScalingRobot>(d, all[p].first),
                                    collision::worldCapsule<ScalingRobot>(d, all[p].second))
              .distance < kScalingActivation)
        ++within[p];
  }
  std::vector<std::size_t> order(all.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return within[x] > within[y]; });
  for (std::size_t i : order) {
    t.pairs.push_back(all[i]);
    t.active_ticks.push_back(within[i]);
  }
  return t;
}

collision::FixedBaseCollisionConfig scalingConfig(const std::string& method, double alpha) {
  MethodParams p;
  p.cbf_alpha = alpha;
  // The tuned RMP (docs/results/mc-collision-tuned), its switch-off distance the common activation distance.
  p.rmp.kp = 20.24;
  p.rmp.lp = 0.008533;
  p.rmp.kd = 64.96;
  p.rmp.vd = 0.09759;
  p.rmp.mu = 0.3525;
  p.rmp.lm = 0.02309;
  p.rmp.eps_d = 0.01534;
  p.rmp.eps_m = 0.001827;
  p.rmp.r = kScalingActivation;
  p.apf.range = kScalingActivation;
  p.cbf_activation_distance = kScalingActivation;
  p.cbf_slack.enabled = method == "cbf-slack";
  p.torque_limits = collision::TorqueLimitMode::kAllMethods;
  CollisionMethod m{};
  const std::string name = method == "cbf-slack" ? "cbf" : method;
  if (!collision::parseCollisionMethod(name, m))
    throw std::invalid_argument("scaling: method '" + method + "' is not one of none, apf, cbf, cbf-slack, rmp");
  return controllerConfig(m, p);
}

ScalingPoint measureScaling(const std::string& method, int pairs, const ScalingTrajectory& traj, int stride,
                            void (*before)(), void (*after)(), double alpha) {
  if (pairs < 1 || pairs > kScalingMaxPairs || pairs > static_cast<int>(traj.pairs.size()))
    throw std::invalid_argument("scaling: pairs must be in 1.." + std::to_string(kScalingMaxPairs));
  if (stride < 1) throw std::invalid_argument("scaling: stride >= 1");
  ScalingController controller(scalingConfig(method, alpha));
  ScalingController::Command cmd;
  cmd.body_orientation.rotation = weldedRotation();
  cmd.num_pairs = pairs;
  for (int i = 0; i < pairs; ++i)
    cmd.pairs[static_cast<std::size_t>(i)] = {traj.pairs[static_cast<std::size_t>(i)].first,
                                              traj.pairs[static_cast<std::size_t>(i)].second};
  ScalingController::Output out;
  Robot::Data d;
  ScalingPoint pt;
  pt.method = method;
  pt.pairs = pairs;
  std::vector<double> us;
  for (std::size_t k = 0; k < traj.q.size(); k += static_cast<std::size_t>(stride)) {
    ScalingController::Wbc::computeModel(d, traj.q[k], traj.v[k]);
    cmd.foot = traj.feet[k];
    if (before) before();
    const auto t0 = std::chrono::steady_clock::now();
    controller.update(d, cmd, out);
    const auto t1 = std::chrono::steady_clock::now();
    if (after) after();
    us.push_back(1e6 * std::chrono::duration<double>(t1 - t0).count());
    const auto& st = out.status;
    if (st.result != ScalingController::Result::kOk) ++pt.failed_ticks;
    int within = 0;
    // The RMP's distances are the WBC's collision set's (the controller's own pair tasks are not evaluated for it).
    for (int i = 0; i < pairs; ++i)
      within += (method == "rmp" ? controller.wholeBodyController().collisionSet().entry(i).task.x
                                 : controller.pairTask(i).x) < kScalingActivation
                    ? 1
                    : 0;
    pt.within_mean += within;
    pt.rows_mean += st.cbf_rows;
    pt.rows_max = std::max(pt.rows_max, st.cbf_rows);
    if (method == "rmp") {
      pt.leaves_mean += st.active_pairs;
      pt.leaves_max = std::max(pt.leaves_max, st.active_pairs);
    } else {
      pt.active_mean += st.active_pairs;
      pt.active_max = std::max(pt.active_max, st.active_pairs);
    }
    pt.iterations_mean += st.qp_iterations;
    pt.iterations_max = std::max(pt.iterations_max, st.qp_iterations);
  }
  pt.ticks = static_cast<int>(us.size());
  const double n = std::max(1, pt.ticks);
  pt.within_mean /= n;
  pt.rows_mean /= n;
  pt.active_mean /= n;
  pt.iterations_mean /= n;
  pt.leaves_mean /= n;
  pt.mean_us = std::accumulate(us.begin(), us.end(), 0.0) / n;
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) {
    pt.p99_us = sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * sorted.size())) - 1)];
    pt.max_us = sorted.back();
  }
  return pt;
}

}  // namespace rmpwbc::sim::mc
