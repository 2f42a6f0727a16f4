// Discrete algebraic Riccati equation (DARE) solver.
#pragma once

#include <Eigen/Core>

#include "rstep/core/common/expected.hpp"

namespace rstep {

/// Solution of X = A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q and the LQR gain
/// K = (R + B^T X B)^-1 B^T X A (u = -K x), with diagnostics.
struct DareSolution {
  Eigen::MatrixXd x;             ///< stabilising solution (n x n, symmetric)
  Eigen::MatrixXd k;             ///< LQR gain (m x n)
  double relative_residual = 0;  ///< ||X - rhs(X)||_F / max(||X||_F, ||Q||_F)
  double spectral_radius = 0;    ///< of A - B K (< 1 for a stabilising solution)
  int doubling_iterations = 0;   ///< iterations of the doubling stage
  int newton_iterations = 0;     ///< Newton-Hewer refinement steps
};

/// Solves the DARE for A (n x n), B (n x m), Q (n x n, symmetric PSD), R (m x m, SPD).
///
/// Method: the structure-preserving doubling algorithm (Chu, Fan, Lin 2005), which converges
/// quadratically and never inverts R when R is tiny relative to B^T X B, followed by
/// Newton-Hewer refinement steps (each a Stein equation solved exactly via the Kronecker form)
/// that restore the digits doubling loses for ill-conditioned weights (R down to 1e-12 in the
/// Nao sets). Fails, naming `name`, if no stabilising solution is found (e.g. an unstable
/// mode that Q does not see).
///
/// Runs at initialisation only: allocates.
Expected<DareSolution> solveDare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                 const char* name);

}  // namespace rstep
