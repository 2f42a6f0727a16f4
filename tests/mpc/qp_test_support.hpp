// Checks shared by the QP solver tests: the KKT conditions of a solution and the comparison
// with the reference solver.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "ipopt_reference.hpp"
#include "rstep/mpc/qp_solver.hpp"

namespace rstep::mpc::test {

/// Largest KKT residual of the solver's last solution of `p`, scaled by the data's size:
/// stationarity, primal feasibility, dual feasibility (mu >= 0) and complementarity.
struct KktResiduals {
  double stationarity = 0;
  double primal = 0;  ///< max(Ai x - bi, |Ae x - be|)
  double dual = 0;    ///< max(-mu)
  double complementarity = 0;
};

inline KktResiduals kktResiduals(const QpProblem& p, const QpSolver& solver) {
  KktResiduals r;
  const Eigen::VectorXd x = solver.x();
  Eigen::VectorXd grad = p.hessian() * x + p.gradient();
  if (p.equalities() > 0) grad += p.eqMatrix().transpose() * solver.eqMultipliers();
  if (p.inequalities() > 0) grad += p.ineqMatrix().transpose() * solver.ineqMultipliers();
  const double scale = 1.0 + p.gradient().cwiseAbs().maxCoeff();
  r.stationarity = grad.cwiseAbs().maxCoeff() / scale;
  if (p.equalities() > 0) {
    r.primal = (p.eqMatrix() * x - p.eqVector()).cwiseAbs().maxCoeff();
  }
  if (p.inequalities() > 0) {
    const Eigen::VectorXd slack = p.ineqVector() - p.ineqMatrix() * x;
    r.primal = std::max(r.primal, -slack.minCoeff());
    r.dual = std::max(0.0, -solver.ineqMultipliers().minCoeff());
    r.complementarity = slack.cwiseProduct(solver.ineqMultipliers()).cwiseAbs().maxCoeff();
  }
  return r;
}

inline void expectKkt(const QpProblem& p, const QpSolver& solver, const char* what) {
  const KktResiduals r = kktResiduals(p, solver);
  EXPECT_LT(r.stationarity, 1e-9) << what;
  EXPECT_LT(r.primal, 1e-9) << what;
  EXPECT_LT(r.dual, 1e-12) << what;
  EXPECT_LT(r.complementarity, 1e-9) << what;
}

/// The solver's optimum against Ipopt's: same objective to 1e-8 relative (of max(1, |f|)),
/// and the same point (the QP is strictly convex).
inline void expectSameAsIpopt(const QpProblem& p, const QpInfo& info, const QpSolver& solver,
                              const char* what) {
  const IpoptResult ref = solveWithIpopt(p);
  ASSERT_TRUE(ref.solved) << what << ": Ipopt status " << ref.status;
  const double scale = std::max(1.0, std::abs(ref.objective));
  EXPECT_LE(std::abs(info.objective - ref.objective), 1e-8 * scale)
      << what << ": rstep " << info.objective << " Ipopt " << ref.objective;
  // The same point, measured in the Hessian's norm (the MPC's feet have a weight of 1e-6, so a
  // Euclidean comparison would test Ipopt's accuracy along directions the cost hardly sees):
  // for a strictly convex QP, 1/2 |x - x*|_H^2 <= f(x) - f(x*).
  const Eigen::VectorXd dx = solver.x() - ref.x;
  EXPECT_LE(0.5 * dx.dot(p.hessian() * dx), 1e-8 * scale) << what;
  // Ipopt's point is feasible as well (so the two optima are comparable).
  if (p.inequalities() > 0) {
    EXPECT_GE((p.ineqVector() - p.ineqMatrix() * ref.x).minCoeff(), -1e-8) << what;
  }
}

}  // namespace rstep::mpc::test
