// Seeded random matrices for the RMP and WBC tests (robot-free).
#pragma once

#include <Eigen/Core>
#include <random>

namespace rmpwbc::test {

template <int R, int C>
Eigen::Matrix<double, R, C> randomMatrix(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) m(i, j) = n(rng);
  return m;
}

// Random SPD matrix B B^T + eps I.
template <int N>
Eigen::Matrix<double, N, N> randomSpd(std::mt19937_64& rng, double eps = 0.1) {
  const Eigen::Matrix<double, N, N> B = randomMatrix<N, N>(rng);
  return B * B.transpose() + eps * Eigen::Matrix<double, N, N>::Identity();
}

// Random PSD matrix of the given rank: B B^T with B N x rank.
template <int N, int Rank>
Eigen::Matrix<double, N, N> randomPsd(std::mt19937_64& rng) {
  const Eigen::Matrix<double, N, Rank> B = randomMatrix<N, Rank>(rng);
  return B * B.transpose();
}

}  // namespace rmpwbc::test
