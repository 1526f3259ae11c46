// Pseudo-inverse of a symmetric positive semi-definite matrix by a truncated eigen-decomposition.
//
// Used for every "small" inverse of the controller: the operational-space inertia Lambda = (J A^-1 J^T)^+ of the
// tasks, the RMP resolve a = M^+ f, and the projected root metric M_rmp^+. All of these are symmetric PSD by
// construction, and all can become singular (a task Jacobian losing rank at a kinematic singularity or after
// projection into a higher task's null space; an RMP metric that is zero when a collision RMP switches off).
//
// Method: S = V diag(l) V^T (Eigen's SelfAdjointEigenSolver: Householder tridiagonalisation plus implicit QR,
// fixed iteration cap, allocation-free for fixed-size and fixed-maximum-size matrices). Eigenvalues
// l_i <= max(abs_tol, rel_tol * max_j l_j) are treated as zero, the rest inverted. Truncation rather than damping
// because it is exact on the feasible part of the hierarchy (tested: higher-priority tasks are realised exactly)
// and the projected metrics have exact null spaces that damping would smear. The default rel_tol = 1e-9 caps the
// condition number of what is inverted at 1e9, well above the conditioning of the real task sets and far below the
// noise level (~1e-13 relative) of the null-space directions created by projection.
//
// Fast path: most of these matrices are comfortably full rank (a feasible task, a full-rank attractor metric), and a
// Cholesky factorisation is several times cheaper than the eigen-decomposition. When the factorisation succeeds with
// min(L_ii)^2 >= kCholeskyPivotRatio * max(L_ii)^2 the exact inverse is returned (then the pseudo-inverse); otherwise,
// or if Cholesky fails, the truncated eigen-decomposition decides the rank. The pivot ratio bounds the condition
// number from below only, so a matrix with condition number above 1/rel_tol that passes the pivot test would be
// inverted rather than truncated; with kCholeskyPivotRatio = 1e-6 this needs a pathologically hidden
// ill-conditioning, and Cholesky remains backward stable there.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>

namespace rmpwbc::rmp {

struct PseudoInverseSettings {
  double rel_tol = 1e-9;   // eigenvalues below rel_tol * largest eigenvalue are dropped (dimensionless)
  double abs_tol = 1e-12;  // ... and below this absolute floor (units of the matrix)
  bool cholesky_fast_path = true;
};

inline constexpr double kCholeskyPivotRatio = 1e-6;

// Writes the pseudo-inverse of the symmetric PSD matrix S into S_pinv; returns the numerical rank.
// MatrixType: a square Eigen matrix type, fixed size or dynamic with a fixed maximum size.
template <class MatrixType>
int symmetricPseudoInverse(const MatrixType& S, MatrixType& S_pinv, const PseudoInverseSettings& settings = {}) {
  const Eigen::Index n = S.rows();
  S_pinv.setZero(n, n);
  if (n == 0) return 0;
  if (settings.cholesky_fast_path) {
    Eigen::LLT<MatrixType> llt(S);
    if (llt.info() == Eigen::Success) {
      const auto d = llt.matrixLLT().diagonal();
      const double dmin = d.minCoeff(), dmax = d.maxCoeff();
      if (dmin > 0.0 && dmin * dmin >= kCholeskyPivotRatio * dmax * dmax && dmin * dmin > settings.abs_tol) {
        S_pinv.setIdentity(n, n);
        llt.solveInPlace(S_pinv);
        return static_cast<int>(n);
      }
    }
  }
  // GCC's -Wmaybe-uninitialized misfires inside Eigen's tridiagonalisation for fixed-maximum-size matrices.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  Eigen::SelfAdjointEigenSolver<MatrixType> eig(S);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  if (eig.info() != Eigen::Success) return -1;
  const auto& l = eig.eigenvalues();
  const double threshold = std::max(settings.abs_tol, settings.rel_tol * std::max(0.0, l.maxCoeff()));
  int rank = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (l(i) > threshold) {
      S_pinv.noalias() += (1.0 / l(i)) * eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
      ++rank;
    }
  }
  return rank;
}

// Compiled once, in symmetric_pseudo_inverse.cpp, for the matrix types the controllers use: Eigen's
// eigen-solver costs seconds of compile per type in every unit that instantiates it (the controller, its tests and
// the RMP tests all do). Any other type is instantiated where it is used.
template <int kRows, int kMaxRows = kRows>
using SymmetricMatrix = Eigen::Matrix<double, kRows, kRows, Eigen::ColMajor, kMaxRows, kMaxRows>;
// The attractor's 3-D foot task; Pat's and Mini Cheetah's joint spaces (nv 12 and 18); the null-space levels (up
// to 6 rows: Pat's tasks and two point contacts; 12: four point contacts).
extern template int symmetricPseudoInverse(const SymmetricMatrix<3>&, SymmetricMatrix<3>&,
                                           const PseudoInverseSettings&);
extern template int symmetricPseudoInverse(const SymmetricMatrix<6>&, SymmetricMatrix<6>&,
                                           const PseudoInverseSettings&);
extern template int symmetricPseudoInverse(const SymmetricMatrix<12>&, SymmetricMatrix<12>&,
                                           const PseudoInverseSettings&);
extern template int symmetricPseudoInverse(const SymmetricMatrix<18>&, SymmetricMatrix<18>&,
                                           const PseudoInverseSettings&);
extern template int symmetricPseudoInverse(const SymmetricMatrix<Eigen::Dynamic, 6>&,
                                           SymmetricMatrix<Eigen::Dynamic, 6>&, const PseudoInverseSettings&);
extern template int symmetricPseudoInverse(const SymmetricMatrix<Eigen::Dynamic, 12>&,
                                           SymmetricMatrix<Eigen::Dynamic, 12>&, const PseudoInverseSettings&);

}  // namespace rmpwbc::rmp
