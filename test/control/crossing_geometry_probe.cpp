// Development probe (not a test): which crossed stances Pat's legs allow. For a right swing foot landing across
// the left stance foot (own-side offset -c, fore-aft offset dx, heading frame), both feet on the ground, the base
// upright at the body height above the feet's midpoint, each leg solved by inverse kinematics (Gauss-Newton on the
// generated model's foot Jacobian, knees bent), it prints the smallest capsule distance between the legs (shanks
// and thighs, every pair of different legs) and which pair it is. The stepping region's keep-out must contain
// every footstep whose crossed stance has the legs touching: that is what the crossing clearance is derived from.
// usage: crossing_geometry_probe [body_height_m] [max_crossing_m] [step_m]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim_host/scenarios/pat_stepping_setup.hpp"
#include "firmware/geometry/capsule_distance.hpp"
#include "test/support/probe_arguments.hpp"

using rmpwbc::sim::Pat;

namespace {

rmpwbc::geometry::Capsule worldCapsule(const Pat::Data& d, int index) {
  const auto& c = Pat::kDescription.capsules[static_cast<std::size_t>(index)];
  const auto b = static_cast<std::size_t>(c.body);
  const Eigen::Vector3d p0(c.p0[0], c.p0[1], c.p0[2]), p1(c.p1[0], c.p1[1], c.p1[2]);
  return {d.body_position[b] + d.body_rotation[b] * p0, d.body_position[b] + d.body_rotation[b] * p1, c.radius};
}

// Joint angles that put both feet at the targets with the base fixed; false if the residual stays above 1 mm.
bool solveFeet(Pat::ConfigVector& q, const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
  Pat::Data d{};
  for (int it = 0; it < 100; ++it) {
    Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
    Pat::computeFootKinematics(d);
    const Eigen::Vector3d e[2] = {left - d.foot_position[0], right - d.foot_position[1]};
    if (e[0].norm() < 1e-6 && e[1].norm() < 1e-6) return true;
    for (int f = 0; f < 2; ++f) {
      const Eigen::Matrix3d J = d.foot_jacobian[static_cast<std::size_t>(f)].block<3, 3>(0, 6 + 3 * f);
      const Eigen::Vector3d dq = (J.transpose() * J + 1e-6 * Eigen::Matrix3d::Identity()).ldlt().solve(J.transpose() * e[f]);
      q.segment<3>(7 + 3 * f) += dq.cwiseMax(-0.2).cwiseMin(0.2);
    }
  }
  Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
  Pat::computeFootKinematics(d);
  return (left - d.foot_position[0]).norm() < 1e-3 && (right - d.foot_position[1]).norm() < 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  const rmpwbc::test::ProbeArguments args(argc, argv, "crossing_geometry_probe",
                                          "[body_height_m] [max_crossing_m] [step_m]", 0, 3);
  const double height = args.real(1, 0.40, "body_height_m");
  const double max_crossing = args.real(2, 0.12, "max_crossing_m");
  const double step = args.real(3, 0.01, "step_m");
  if (!(height > 0.25 && height < 0.5) || !(max_crossing >= 0.0 && max_crossing < 0.3) || !(step > 1e-3)) {
    args.fail("need body height in (0.25, 0.5) m, max crossing in [0, 0.3) m, step > 1 mm");
  }
  static const char* kNames[] = {"l_thigh", "l_shank", "r_thigh", "r_shank"};
  const double foot_z = 0.01;  // foot-centre height on the ground (the foot sphere's radius)
  std::printf("right foot beside or across the left stance foot: rows crossing c (m, < 0: not crossed, -c to its own side), columns fore-aft dx (m); cell = smallest "
              "capsule distance between the legs in mm (x: no IK solution)\n");
  std::printf("   c \\ dx");
  for (double dx = -0.12; dx <= 0.12 + 1e-9; dx += 0.02) std::printf(" %+6.2f", dx);
  std::printf("   | smallest |dx| with distance >= 5 mm (pair at dx = 0)\n");
  for (double c = -0.10; c <= max_crossing + 1e-9; c += step) {
    std::printf("  %6.3f ", c);
    double clear_forward = -1.0;
    std::string pair_at_zero = "-";
    for (double dx = -0.12; dx <= 0.12 + 1e-9; dx += 0.02) {
      // Stance (left) foot at the origin, swing (right) foot at (dx, +c): crossed to the left of it.
      const Eigen::Vector3d left(0.0, 0.0, foot_z);
      const Eigen::Vector3d right(dx, c, foot_z);
      Pat::ConfigVector q = rmpwbc::sim::standingConfiguration({});
      q[0] = 0.5 * dx;
      q[1] = 0.5 * c;
      q[2] = height;
      if (!solveFeet(q, left, right)) {
        std::printf("      x");
        continue;
      }
      Pat::Data d{};
      Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
      double best = 1e9;
      int bi = -1, bj = -1;
      for (int i = 0; i < 2; ++i) {
        for (int j = 2; j < 4; ++j) {
          const double dist = rmpwbc::geometry::capsuleDistance(worldCapsule(d, i), worldCapsule(d, j)).distance;
          if (dist < best) {
            best = dist;
            bi = i;
            bj = j;
          }
        }
      }
      std::printf(" %6.1f", 1e3 * best);
      if (std::abs(dx) < 1e-9) pair_at_zero = std::string(kNames[bi]) + "/" + kNames[bj];
    }
    // The smallest forward offset (fine steps) whose stance keeps the legs 5 mm apart.
    for (double dx = 0.0; dx <= 0.2 + 1e-9; dx += 0.0025) {
      Pat::ConfigVector q = rmpwbc::sim::standingConfiguration({});
      q[0] = 0.5 * dx;
      q[1] = 0.5 * c;
      q[2] = height;
      if (!solveFeet(q, Eigen::Vector3d(0.0, 0.0, foot_z), Eigen::Vector3d(dx, c, foot_z))) continue;
      Pat::Data d{};
      Pat::updateKinematics(d, q, Pat::TangentVector::Zero());
      double best = 1e9;
      for (int i = 0; i < 2; ++i) {
        for (int j = 2; j < 4; ++j) {
          best = std::min(best, rmpwbc::geometry::capsuleDistance(worldCapsule(d, i), worldCapsule(d, j)).distance);
        }
      }
      if (best >= 0.005) {
        clear_forward = dx;
        break;
      }
    }
    std::printf("   | %6.4f (%s)\n", clear_forward, pair_at_zero.c_str());
  }
  return 0;
}
