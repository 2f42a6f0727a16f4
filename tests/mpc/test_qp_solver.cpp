// The Goldfarb-Idnani solver against Ipopt on random strictly convex QPs, warm starts, and the
// reported failures (infeasible, iteration cap, not convex, too large).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "ipopt_reference.hpp"
#include "qp_test_support.hpp"
#include "rstep/mpc/qp_solver.hpp"
#include "sanitizer.hpp"

namespace rstep::mpc {
namespace {

/// A random strictly convex QP with n variables, me equalities and mi inequalities, feasible by
/// construction (the rows hold at a random point, about a third of them with equality).
QpProblem randomFeasibleQp(std::mt19937_64& rng, int n, int me, int mi) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  QpProblem p(n, me, mi);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
  }
  p.hessian() = m * m.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) p.gradient()(i) = 3.0 * normal(rng);
  Eigen::VectorXd feasible(n);
  for (int i = 0; i < n; ++i) feasible(i) = normal(rng);
  for (int k = 0; k < me; ++k) {
    for (int j = 0; j < n; ++j) p.eqMatrix()(k, j) = normal(rng);
  }
  p.eqVector() = p.eqMatrix() * feasible;
  for (int k = 0; k < mi; ++k) {
    for (int j = 0; j < n; ++j) p.ineqMatrix()(k, j) = normal(rng);
    const double margin = uniform(rng) < 0.33 ? 0.0 : uniform(rng);
    p.ineqVector()(k) = p.ineqMatrix().row(k).dot(feasible) + margin;
  }
  return p;
}

TEST(QpSolver, UnconstrainedIsTheNewtonPoint) {
  QpProblem p(2, 0, 0);
  p.hessian() << 2, 0, 0, 4;
  p.gradient() << -2, -4;
  QpSolver solver;
  solver.reserve(2, 0, 0);
  const QpInfo info = solver.solve(p);
  ASSERT_EQ(info.status, QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()(0), 1.0, 1e-15);
  EXPECT_NEAR(solver.x()(1), 1.0, 1e-15);
  EXPECT_NEAR(info.objective, -3.0, 1e-14);
}

TEST(QpSolver, OneActiveBoundHasTheTextbookMultiplier) {
  // min 1/2 |x|^2 - x0 subject to x0 <= 0.5: x = (0.5, 0), mu = 0.5.
  QpProblem p(2, 0, 1);
  p.setZero();
  p.hessian().setIdentity();
  p.gradient() << -1, 0;
  p.ineqMatrix() << 1, 0;
  p.ineqVector() << 0.5;
  QpSolver solver;
  solver.reserve(2, 0, 1);
  const QpInfo info = solver.solve(p);
  ASSERT_EQ(info.status, QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()(0), 0.5, 1e-15);
  EXPECT_NEAR(solver.ineqMultipliers()(0), 0.5, 1e-15);
  ASSERT_EQ(solver.activeSet().size(), 1u);
  EXPECT_EQ(solver.activeSet()[0], 0);
}

TEST(QpSolver, MatchesIpoptOnRandomProblems) {
  std::mt19937_64 rng(20161009);
  std::uniform_int_distribution<int> size(1, 24);
  QpSolver solver;
  solver.reserve(24, 3, 60);
  int active_total = 0;
  for (int trial = 0; trial < 700; ++trial) {  // + 300 real MPC instances in test_mpc
    const int n = size(rng);
    const int me = std::min(n - 1, trial % 4 == 0 ? 2 : 0);
    const int mi = std::uniform_int_distribution<int>(0, 2 * n + 10)(rng);
    const QpProblem p = randomFeasibleQp(rng, n, std::max(me, 0), mi);
    const QpInfo info = solver.solve(p);
    const std::string what = "random trial " + std::to_string(trial);
    ASSERT_EQ(info.status, QpStatus::kOptimal) << what;
    active_total += info.active;
    test::expectKkt(p, solver, what.c_str());
    if (trial % test::ipoptEvery() == 0) test::expectSameAsIpopt(p, info, solver, what.c_str());
  }
  EXPECT_GT(active_total, 700);  // the instances do exercise the active set
}

TEST(QpSolver, WarmStartGivesTheColdSolution) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  QpSolver cold;
  QpSolver warm;
  cold.reserve(20, 0, 50);
  warm.reserve(20, 0, 50);
  int warm_kept = 0;
  for (int trial = 0; trial < 200; ++trial) {
    QpProblem p = randomFeasibleQp(rng, 20, 0, 50);
    ASSERT_EQ(warm.solve(p).status, QpStatus::kOptimal);
    const std::vector<int> previous(warm.activeSet().begin(), warm.activeSet().end());
    // A nearby problem, as from one MPC sample to the next; and a wrong guess on every 5th.
    for (int i = 0; i < 20; ++i) p.gradient()(i) += 0.05 * normal(rng);
    std::vector<int> guess = previous;
    if (trial % 5 == 0) guess = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    const QpInfo a = cold.solve(p);
    const QpInfo b = warm.solve(p, guess);
    ASSERT_EQ(a.status, QpStatus::kOptimal);
    ASSERT_EQ(b.status, QpStatus::kOptimal);
    warm_kept += b.warm_start_kept;
    EXPECT_NEAR(a.objective, b.objective, 1e-10 * std::max(1.0, std::abs(a.objective)));
    EXPECT_LT((cold.x() - warm.x()).cwiseAbs().maxCoeff(), 1e-8);
    test::expectKkt(p, warm, "warm");
    if (trial % 5 != 0) {
      EXPECT_LE(b.iterations, a.iterations) << trial;
    }
  }
  EXPECT_GT(warm_kept, 0);
}

TEST(QpSolver, ReportsInfeasibleProblems) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  QpSolver solver;
  solver.reserve(12, 2, 40);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 10;
    QpProblem p = randomFeasibleQp(rng, n, 0, 30);
    // Rows 0 and 1: a'x <= -1 and -a'x <= -1 (a'x >= 1) cannot both hold.
    for (int j = 0; j < n; ++j) p.ineqMatrix()(0, j) = normal(rng);
    p.ineqMatrix().row(1) = -p.ineqMatrix().row(0);
    p.ineqVector()(0) = -1.0;
    p.ineqVector()(1) = -1.0;
    const QpInfo info = solver.solve(p);
    EXPECT_EQ(info.status, QpStatus::kInfeasible) << trial;
    // Ipopt agrees that there is no solution (slow to say so; not under ASan, 20 s there).
    if (!test::kSanitized && trial % 50 == 0) {
      EXPECT_FALSE(test::solveWithIpopt(p).solved) << trial;
    }
    // With a warm start from rows that cannot all be active: still infeasible.
    const std::vector<int> guess{0, 2, 3};
    EXPECT_EQ(solver.solve(p, guess).status, QpStatus::kInfeasible) << trial;
  }
  // Inconsistent equalities against an inequality: x0 = 1 and x0 <= 0.
  QpProblem p(2, 1, 1);
  p.setZero();
  p.hessian().setIdentity();
  p.eqMatrix() << 1, 0;
  p.eqVector() << 1;
  p.ineqMatrix() << 1, 0;
  p.ineqVector() << 0;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
}

TEST(QpSolver, ReportsIterationCapNotConvexTooLarge) {
  std::mt19937_64 rng(3);
  QpProblem p = randomFeasibleQp(rng, 20, 0, 60);
  QpSolver solver(QpSettings{1, 1e-10});
  solver.reserve(20, 0, 60);
  QpInfo info = solver.solve(p);
  // The random problem needs more than one addition (checked with the default cap).
  QpSolver reference;
  reference.reserve(20, 0, 60);
  ASSERT_GT(reference.solve(p).iterations, 1);
  EXPECT_EQ(info.status, QpStatus::kIterationLimit);

  p.hessian()(0, 0) = -1.0;
  EXPECT_EQ(reference.solve(p).status, QpStatus::kNotConvex);

  QpProblem big = randomFeasibleQp(rng, 21, 0, 3);
  EXPECT_EQ(reference.solve(big).status, QpStatus::kTooLarge);

  QpProblem dependent(3, 2, 0);
  dependent.setZero();
  dependent.hessian().setIdentity();
  dependent.eqMatrix() << 1, 1, 0, 2, 2, 0;
  dependent.eqVector() << 1, 2;
  reference.reserve(20, 2, 60);
  EXPECT_EQ(reference.solve(dependent).status, QpStatus::kDependentEqualities);
}

}  // namespace
}  // namespace rstep::mpc
