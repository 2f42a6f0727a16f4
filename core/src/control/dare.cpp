#include "rstep/core/control/dare.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <optional>

namespace rstep {
namespace {

using Eigen::MatrixXd;

struct Evaluation {
  MatrixXd k;         // (R + B^T X B)^-1 B^T X A
  MatrixXd residual;  // rhs(X) - X
};

// Residual of the DARE at X in the Joseph form (A-BK)^T X (A-BK) + K^T R K + Q - X, which for
// the optimal K equals the usual form and keeps the symmetry of X.
Evaluation evaluate(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r,
                    const MatrixXd& x) {
  Evaluation out;
  const MatrixXd s = r + b.transpose() * x * b;
  out.k = s.ldlt().solve(b.transpose() * x * a);
  const MatrixXd acl = a - b * out.k;
  MatrixXd rhs = acl.transpose() * x * acl + out.k.transpose() * r * out.k + q;
  out.residual = rhs - x;
  out.residual = 0.5 * (out.residual + out.residual.transpose()).eval();
  return out;
}

// The residual in the usual form A^T X A - A^T X B K + Q - X, reported to the caller: the
// Joseph form above can vanish to the last bit at a Newton fixed point and hide the error.
double usualResidualNorm(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& x,
                         const MatrixXd& k) {
  return (a.transpose() * x * a - a.transpose() * x * b * k + q - x).norm();
}

double spectralRadius(const MatrixXd& m) {
  Eigen::EigenSolver<MatrixXd> solver(m, false);
  if (solver.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

// Solves the Stein equation D - F^T D F = W exactly through its Kronecker form (n <= 4 here,
// so the n^2 x n^2 system is tiny).
MatrixXd solveStein(const MatrixXd& f, const MatrixXd& w) {
  const Eigen::Index n = f.rows();
  const MatrixXd ft = f.transpose();
  MatrixXd kron(n * n, n * n);
  // vec(F^T D F) = (F^T kron F^T) vec(D) for column-major vec.
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) kron.block(i * n, j * n, n, n) = ft(i, j) * ft;
  const MatrixXd lhs = MatrixXd::Identity(n * n, n * n) - kron;
  const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(w.data(), n * n);
  const Eigen::VectorXd d = lhs.partialPivLu().solve(rhs);
  MatrixXd out = Eigen::Map<const MatrixXd>(d.data(), n, n);
  return 0.5 * (out + out.transpose());
}

// Structure-preserving doubling (SDA-1, Chu, Fan, Lin 2005): A_k -> 0, H_k -> X. Fast and
// accurate when G = B R^-1 B^T and Q are balanced; loses digits when R is tiny.
MatrixXd doubling(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r,
                  int& iterations) {
  const Eigen::Index n = a.rows();
  MatrixXd ak = a;
  MatrixXd gk = b * r.ldlt().solve(b.transpose());
  MatrixXd hk = q;
  const MatrixXd identity = MatrixXd::Identity(n, n);
  constexpr int kMaxDoubling = 64;
  for (iterations = 1; iterations <= kMaxDoubling; ++iterations) {
    const Eigen::PartialPivLU<MatrixXd> w(identity + gk * hk);
    const MatrixXd wa = w.solve(ak);  // (I + G H)^-1 A
    const MatrixXd wg = w.solve(gk);  // (I + G H)^-1 G
    const MatrixXd h_next = hk + ak.transpose() * hk * wa;
    gk = gk + ak * wg * ak.transpose();
    gk = 0.5 * (gk + gk.transpose()).eval();
    ak = ak * wa;
    const double change = (h_next - hk).norm();
    hk = 0.5 * (h_next + h_next.transpose());
    if (!hk.allFinite() || !gk.allFinite() || !ak.allFinite()) break;
    if (change <= 1e-15 * hk.norm() && ak.norm() < 1e-8) break;
  }
  return hk;
}

// Stage 0 of solveDare: a stabilising solution exists iff the symplectic pencil has no
// eigenvalue on the unit circle (an undamped mode that Q does not see, e.g. qe = 0 for the
// integrator). The extended pencil M - lambda L, z = (x, costate, u), needs no inverse of R or
// A:  M = [A 0 B; -Q I 0; 0 0 -R],  L = [I 0 0; 0 A^T 0; 0 B^T 0]. Returns the modulus of
// such an eigenvalue, if there is one.
std::optional<double> unitCircleEigenvalue(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q,
                                           const MatrixXd& r) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  MatrixXd mm = MatrixXd::Zero(2 * n + m, 2 * n + m);
  MatrixXd ll = MatrixXd::Zero(2 * n + m, 2 * n + m);
  mm.block(0, 0, n, n) = a;
  mm.block(0, 2 * n, n, m) = b;
  mm.block(n, 0, n, n) = -q;
  mm.block(n, n, n, n) = MatrixXd::Identity(n, n);
  mm.block(2 * n, 2 * n, m, m) = -r;
  ll.block(0, 0, n, n) = MatrixXd::Identity(n, n);
  ll.block(n, n, n, n) = a.transpose();
  ll.block(2 * n, n, m, n) = b.transpose();
  Eigen::GeneralizedEigenSolver<MatrixXd> pencil(mm, ll, false);
  if (pencil.info() != Eigen::Success) return std::nullopt;
  for (Eigen::Index i = 0; i < pencil.alphas().size(); ++i) {
    const double alpha = std::abs(pencil.alphas()(i));
    const double beta = std::abs(pencil.betas()(i));
    if (beta > 1e-12 * std::max(alpha, 1.0) && std::abs(alpha / beta - 1.0) < 1e-7) {
      return alpha / beta;
    }
  }
  return std::nullopt;
}

// Stage 2: Newton-Hewer iteration on the true R. From a stabilising K every iterate stays
// stabilising and X decreases monotonically to the solution (Hewer 1971); convergence is
// quadratic near it. Each step solves a Stein equation exactly. `k` is updated.
MatrixXd newtonHewer(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& r,
                     const MatrixXd& x_start, MatrixXd& k, int& iterations) {
  MatrixXd x = x_start;  // only the start of the change measure
  constexpr int kMaxNewton = 100;
  for (int it = 0; it < kMaxNewton; ++it) {
    const MatrixXd acl = a - b * k;
    const MatrixXd x_next = solveStein(acl, q + k.transpose() * r * k);
    if (!x_next.allFinite()) break;
    ++iterations;
    const double change = (x_next - x).norm();
    x = x_next;
    k = evaluate(a, b, q, r, x).k;
    if (change <= 1e-14 * x.norm()) break;
  }
  return x;
}

// Stage 3: defect correction (the same Newton step on the residual), keeping the best.
MatrixXd defectCorrection(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q,
                          const MatrixXd& r, MatrixXd x) {
  Evaluation ev = evaluate(a, b, q, r, x);
  double best = ev.residual.norm();
  MatrixXd best_x = x;
  for (int it = 0; it < 3 && best > 0; ++it) {
    const MatrixXd d = solveStein(a - b * ev.k, ev.residual);
    if (!d.allFinite()) break;
    x = best_x + d;
    ev = evaluate(a, b, q, r, x);
    if (!(ev.residual.norm() < best)) break;
    best = ev.residual.norm();
    best_x = x;
  }
  return best_x;
}

}  // namespace

Expected<DareSolution> solveDare(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q,
                                 const MatrixXd& r, const char* name) {
  const auto fail = [&](const std::string& value, const std::string& why) {
    return Error{name, value, why};
  };
  DareSolution sol;

  // Stage 0: no eigenvalue of the pencil on the unit circle.
  if (const auto modulus = unitCircleEigenvalue(a, b, q, r)) {
    return fail("a closed-loop eigenvalue of modulus " + formatValue(*modulus),
                "the DARE must have a stabilising solution: a mode on or numerically at the "
                "unit circle is not penalised by Q against R (check the ratio of the weights)");
  }

  // Stage 1: a stabilising gain from doubling on balanced, detectable weights: Q + |Q| I
  // makes every mode visible (the LIPM's divergent CoM mode is invisible to a ZMP-only Q) and
  // R ~ B^T Q B avoids the cancellation of cheap control (R = 1e-10 in the Nao sets). Any such
  // weights give a stabilising gain; stage 2 moves it to the true Q and R.
  const double q_scale = q.norm() > 0 ? q.norm() : 1.0;
  const MatrixXd q_start = q + q_scale * MatrixXd::Identity(a.rows(), a.rows());
  const double r_scale = (b.transpose() * q_start * b).norm();
  const MatrixXd r_start = r_scale > 0 ? MatrixXd(r * (r_scale / r.norm())) : r;
  const MatrixXd x_start = doubling(a, b, q_start, r_start, sol.doubling_iterations);
  if (!x_start.allFinite()) {
    return fail("doubling diverged",
                "the DARE must have a stabilising solution (is every "
                "unstable mode reachable by B?)");
  }
  MatrixXd k = evaluate(a, b, q_start, r_start, x_start).k;
  if (!(spectralRadius(a - b * k) < 1.0)) {
    return fail("closed-loop spectral radius " + formatValue(spectralRadius(a - b * k)),
                "the DARE must have a stabilising solution (is every unstable mode reachable "
                "by B?)");
  }

  // Stages 2 and 3: Newton-Hewer on the true weights, then defect correction.
  const MatrixXd x = newtonHewer(a, b, q, r, x_start, k, sol.newton_iterations);
  const MatrixXd best_x = defectCorrection(a, b, q, r, x);
  const Evaluation ev = evaluate(a, b, q, r, best_x);

  sol.x = best_x;
  sol.k = ev.k;
  const double scale = std::max(sol.x.norm(), q.norm());
  const double residual = usualResidualNorm(a, b, q, sol.x, sol.k);
  sol.relative_residual = scale > 0 ? residual / scale : residual;
  sol.spectral_radius = spectralRadius(a - b * sol.k);
  if (!sol.x.allFinite() || !sol.k.allFinite() || !std::isfinite(sol.relative_residual)) {
    return fail("non-finite solution", "the DARE must have a stabilising solution");
  }
  if (!(sol.spectral_radius < 1.0 - 1e-9)) {
    return fail("closed-loop spectral radius " + formatValue(sol.spectral_radius),
                "the DARE must have a stabilising solution (closed-loop spectral radius < 1); "
                "every unstable or marginal mode must be penalised by Q");
  }
  if (!(sol.relative_residual < 1e-8)) {
    return fail("relative residual " + formatValue(sol.relative_residual),
                "the DARE solution must be accurate (relative residual < 1e-8); the weights "
                "are too ill-conditioned");
  }
  return sol;
}

}  // namespace rstep
