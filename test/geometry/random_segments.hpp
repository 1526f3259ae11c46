// Random segment pairs for the geometry tests, covering the degenerate configurations on purpose.
#pragma once

#include <Eigen/Core>
#include <random>

namespace rmpwbc::test {

struct SegmentPair {
  Eigen::Vector3d p0, p1, q0, q1;
  int kind;
};

inline Eigen::Vector3d randomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  const double x = u(rng);
  const double y = u(rng);
  const double z = u(rng);
  return {x, y, z};
}

// kinds: 0 general, 1 parallel, 2 collinear, 3 A is a point, 4 B is a point, 5 both points,
//        6 intersecting, 7 identical, 8 nearly parallel, 9 touching at end points
inline SegmentPair randomSegmentPair(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind_dist(0, 9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SegmentPair sp;
  sp.kind = kind_dist(rng);
  sp.p0 = randomVector(rng, 0.3);
  sp.p1 = randomVector(rng, 0.3);
  sp.q0 = randomVector(rng, 0.3);
  sp.q1 = randomVector(rng, 0.3);
  const Eigen::Vector3d u = sp.p1 - sp.p0;
  switch (sp.kind) {
    case 1: sp.q1 = sp.q0 + (unit(rng) - 0.5) * 3.0 * u; break;
    case 2: sp.q0 = sp.p0 + (unit(rng) * 3.0 - 1.0) * u; sp.q1 = sp.p0 + (unit(rng) * 3.0 - 1.0) * u; break;
    case 3: sp.p1 = sp.p0; break;
    case 4: sp.q1 = sp.q0; break;
    case 5: sp.p1 = sp.p0; sp.q1 = sp.q0; if (unit(rng) < 0.2) sp.q0 = sp.q1 = sp.p0; break;
    case 6: {
      const Eigen::Vector3d x = sp.p0 + unit(rng) * u;
      const double t = unit(rng);
      const Eigen::Vector3d d = randomVector(rng, 0.3);
      sp.q0 = x - t * d;
      sp.q1 = x + (1.0 - t) * d;
      break;
    }
    case 7: sp.q0 = sp.p0; sp.q1 = sp.p1; break;
    case 8: sp.q1 = sp.q0 + u + randomVector(rng, 1e-7); break;
    case 9: sp.q0 = (unit(rng) < 0.5) ? sp.p0 : sp.p1; break;
    default: break;
  }
  return sp;
}

}  // namespace rmpwbc::test
