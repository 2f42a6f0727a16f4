// solveDare: the Riccati residual, independent solutions (closed form, long-double fixed-point
// iteration), the gain formula, stabilisation, and refusal when no stabilising solution exists.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "rstep/core/control/dare.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

using Eigen::MatrixXd;
using test::relTol;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

double spectralRadius(const MatrixXd& m) {
  return Eigen::EigenSolver<MatrixXd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

// K = (R + B^T X B)^-1 B^T X A, recomputed here from X.
MatrixXd lqrGain(const MatrixXd& a, const MatrixXd& b, const MatrixXd& r, const MatrixXd& x) {
  return (r + b.transpose() * x * b).fullPivLu().solve(b.transpose() * x * a);
}

// The stabilising root of the scalar DARE x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q, i.e. of
// b^2 x^2 + beta x - q r = 0 with beta = r - q b^2 - a^2 r; the form avoids cancellation.
double scalarDare(double a, double b, double q, double r) {
  const double b2 = b * b;
  const double beta = r - q * b2 - a * a * r;
  const double root = std::sqrt(beta * beta + 4 * b2 * q * r);
  return beta <= 0 ? (-beta + root) / (2 * b2) : 2 * q * r / (beta + root);
}

// Fixed-point Riccati iteration X <- A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q from X0,
// in long double, until it stops changing: slow, but a method independent of the solver's.
MatrixXd riccatiIteration(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q,
                          const MatrixXd& r, const MatrixXd& x0, int max_iterations,
                          int& iterations) {
  using M = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const M al = a.cast<long double>(), bl = b.cast<long double>(), ql = q.cast<long double>(),
          rl = r.cast<long double>();
  M x = x0.cast<long double>();
  for (iterations = 0; iterations < max_iterations; ++iterations) {
    const M bxa = bl.transpose() * x * al;
    const M s = rl + bl.transpose() * x * bl;
    M next = al.transpose() * x * al - bxa.transpose() * s.fullPivLu().solve(bxa) + ql;
    next = ((next + next.transpose()) / 2).eval();
    const long double change = (next - x).norm();
    x = next;
    if (change <= 1e-17L * x.norm()) break;
  }
  return x.cast<double>();
}

// The controller DARE of the Nao2012 set (the augmented system of the preview control (5))
// stays accurate for R over 14 decades, the property the tiny R = 1e-10 of the Nao sets relies on.
TEST(Dare, NaoAugmentedResidualTinyForRFrom1em12To1e2) {
  for (int exponent = -12; exponent <= 2; ++exponent) {
    PreviewParameters p = test::nao2012();
    p.r = std::pow(10.0, exponent);
    const test::Augmented s = test::augmented(p);
    SCOPED_TRACE("R = " + std::to_string(p.r));
    auto sol = solveDare(s.at, s.bt, s.qt, s.r, "test.nao");
    ASSERT_TRUE(sol) << sol.error().message();
    EXPECT_LT(test::dareResidual(s.at, s.bt, s.qt, s.r, sol->x), 1e-12);
    EXPECT_LT(sol->relative_residual, 1e-12);
    EXPECT_LT(test::relDiff(sol->x, sol->x.transpose()), 1e-14) << "X symmetric";
    EXPECT_LT(test::relDiff(sol->k, lqrGain(s.at, s.bt, s.r, sol->x)), 1e-10);
    const double rho = spectralRadius(s.at - s.bt * sol->k);
    EXPECT_LT(rho, 1.0);
    EXPECT_NEAR(sol->spectral_radius, rho, 1e-12);
  }
}

// The authors' robot weights as well, over the same decades.
TEST(Dare, RobotWeightsResidualTinyForRFrom1em12To1e2) {
  for (int exponent = -12; exponent <= 2; exponent += 2) {
    PreviewParameters p = test::nao2012();
    p.qe = 0.4;
    p.qx = 0.8;
    p.r = std::pow(10.0, exponent);
    const test::Augmented s = test::augmented(p);
    SCOPED_TRACE("R = " + std::to_string(p.r));
    auto sol = solveDare(s.at, s.bt, s.qt, s.r, "test.robot");
    ASSERT_TRUE(sol) << sol.error().message();
    EXPECT_LT(test::dareResidual(s.at, s.bt, s.qt, s.r, sol->x), 1e-12);
    EXPECT_LT(spectralRadius(s.at - s.bt * sol->k), 1.0);
  }
}

TEST(Dare, ScalarMatchesQuadraticFormula) {
  struct Case {
    double a, b, q, r;
  };
  const Case cases[] = {
      {0.5, 1.0, 1.0, 1.0},     {1.5, 1.0, 1.0, 1.0},  {1.0, 1.0, 1.0, 1.0},
      {1.0, 0.01, 10.0, 1e-10}, {-2.0, 0.3, 2.0, 5.0}, {0.9, 2.0, 1e-6, 1e2},
      {1.2, 1.0, 1.0, 1e-12},   {0.1, 1.0, 1e3, 1e-3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("a = " + std::to_string(c.a) + ", b = " + std::to_string(c.b) +
                 ", q = " + std::to_string(c.q) + ", r = " + std::to_string(c.r));
    auto sol = solveDare(scalar(c.a), scalar(c.b), scalar(c.q), scalar(c.r), "test.scalar");
    ASSERT_TRUE(sol) << sol.error().message();
    const double x = scalarDare(c.a, c.b, c.q, c.r);
    EXPECT_NEAR(sol->x(0, 0), x, relTol(x, 1e-12));
    const double k = c.b * x * c.a / (c.r + c.b * c.b * x);
    EXPECT_NEAR(sol->k(0, 0), k, relTol(k, 1e-11, 1e-15));
    EXPECT_LT(std::abs(c.a - c.b * sol->k(0, 0)), 1.0);
  }
}

// The divergent CoM mode of the LIPM, (c, c', p, v) = (1, omega, 0, 0), is invisible to
// Qt = diag(Qe, C^T Qx C): the augmented system is not detectable. The plain iteration from X0 = Q
// then converges to the minimal, non-stabilising solution; from a positive definite X0 it
// converges to the stabilising one (in about 400 steps: the mirrored mode contracts by
// (1 / (1 + omega dt))^2 per step). Long double keeps the digits that R = 1e-10 costs.
TEST(Dare, NaoAugmentedMatchesLongDoubleRiccatiIteration) {
  for (double r : {1e-10, 1e-6, 1.0}) {
    PreviewParameters p = test::nao2012();
    p.r = r;
    SCOPED_TRACE("R = " + std::to_string(r));
    const test::Augmented s = test::augmented(p);
    auto sol = solveDare(s.at, s.bt, s.qt, s.r, "test.nao");
    ASSERT_TRUE(sol) << sol.error().message();
    int iterations = 0;
    const MatrixXd x0 = s.qt + MatrixXd::Identity(4, 4);
    const MatrixXd x = riccatiIteration(s.at, s.bt, s.qt, s.r, x0, 20000, iterations);
    ASSERT_LT(iterations, 20000) << "the reference iteration did not converge";
    EXPECT_LT(test::relDiff(sol->x, x), 1e-12);
    EXPECT_LT(test::relDiff(sol->k, lqrGain(s.at, s.bt, s.r, x)), 1e-12);
  }
}

TEST(Dare, NaoAugmentedIterationFromQFindsOnlyTheNonStabilisingSolution) {
  const PreviewParameters p = test::nao2012();
  const test::Augmented s = test::augmented(p);
  int iterations = 0;
  const MatrixXd x = riccatiIteration(s.at, s.bt, s.qt, s.r, s.qt, 20000, iterations);
  ASSERT_LT(iterations, 20000);
  EXPECT_LT(test::dareResidual(s.at, s.bt, s.qt, s.r, x), 1e-12) << "a solution ...";
  EXPECT_GT(spectralRadius(s.at - s.bt * lqrGain(s.at, s.bt, s.r, x)), 1.0)
      << "... but not the stabilising one";
  auto sol = solveDare(s.at, s.bt, s.qt, s.r, "test.nao");
  ASSERT_TRUE(sol);
  EXPECT_GT(test::relDiff(sol->x, x), 0.5) << "the solver must not return it";
  // The divergent mode 1 + omega dt is mirrored to its inverse.
  const double omega = std::sqrt(p.g / p.zc);
  EXPECT_NEAR(sol->spectral_radius, 1.0 / (1.0 + omega * p.dt), 1e-9);
}

// The same on a small non-symmetric 3-state system with two inputs.
TEST(Dare, SmallSystemMatchesLongDoubleRiccatiIteration) {
  MatrixXd a(3, 3), b(3, 2), q(3, 3), r(2, 2);
  a << 1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.02;
  b << 1.0, 0.0, 0.2, 0.5, 0.0, 1.0;
  q << 2.0, 0.5, 0.0, 0.5, 1.0, 0.1, 0.0, 0.1, 0.5;
  r << 1.0, 0.2, 0.2, 0.5;
  auto sol = solveDare(a, b, q, r, "test.small");
  ASSERT_TRUE(sol) << sol.error().message();
  int iterations = 0;
  const MatrixXd x = riccatiIteration(a, b, q, r, q, 100000, iterations);
  ASSERT_LT(iterations, 100000);
  EXPECT_LT(test::relDiff(sol->x, x), 1e-13);
  EXPECT_LT(test::relDiff(sol->k, lqrGain(a, b, r, x)), 1e-13);
  EXPECT_LT(test::dareResidual(a, b, q, r, sol->x), 1e-13);
  EXPECT_LT(spectralRadius(a - b * sol->k), 1.0);
}

// A = 2 unseen by Q = 0: the minimal solution X = 0 (K = 0) is not stabilising; the stabilising
// one is X = 3 (x^2 - 3x = 0), K = 1.5, which mirrors the pole to 1/2.
TEST(Dare, ScalarUnobservableUnstableModeGetsStabilisingSolution) {
  auto sol = solveDare(scalar(2.0), scalar(1.0), scalar(0.0), scalar(1.0), "test.mirror");
  ASSERT_TRUE(sol) << sol.error().message();
  EXPECT_NEAR(sol->x(0, 0), 3.0, 1e-12);
  EXPECT_NEAR(sol->k(0, 0), 1.5, 1e-12);
  EXPECT_NEAR(sol->spectral_radius, 0.5, 1e-12);
}

// Two modes: 2 (unstable, Q does not see it) and 0.5 (seen). Still stabilised.
TEST(Dare, UnobservableUnstableModeGetsStabilisingSolution) {
  MatrixXd a(2, 2), b(2, 1), q(2, 2);
  a << 2.0, 0.0, 0.0, 0.5;
  b << 1.0, 1.0;
  q << 0.0, 0.0, 0.0, 1.0;
  auto sol = solveDare(a, b, q, scalar(1.0), "test.unobservable");
  ASSERT_TRUE(sol) << sol.error().message();
  EXPECT_LT(spectralRadius(a - b * sol->k), 1.0);
  EXPECT_LT(test::dareResidual(a, b, q, scalar(1.0), sol->x), 1e-13);
  EXPECT_GT(sol->x(0, 0), 0.1) << "the unseen unstable mode costs control effort";
}

// qe = 0: the integrator of the augmented system (eigenvalue 1) is invisible to Q.
TEST(Dare, RefusesPreviewSystemWithQeZeroNamingTheName) {
  PreviewParameters p = test::nao2012();
  p.qe = 0.0;
  p.qx = 1.0;
  const test::Augmented s = test::augmented(p);
  auto sol = solveDare(s.at, s.bt, s.qt, s.r, "my.weights");
  ASSERT_FALSE(sol);
  EXPECT_EQ(sol.error().parameter, "my.weights");
  EXPECT_FALSE(sol.error().allowed.empty());
}

TEST(Dare, RefusesIdentityWithZeroQ) {
  auto one = solveDare(scalar(1.0), scalar(1.0), scalar(0.0), scalar(1.0), "scalar.identity");
  ASSERT_FALSE(one);
  EXPECT_EQ(one.error().parameter, "scalar.identity");

  const MatrixXd i2 = MatrixXd::Identity(2, 2);
  auto two = solveDare(i2, i2, MatrixXd::Zero(2, 2), i2, "matrix.identity");
  ASSERT_FALSE(two);
  EXPECT_EQ(two.error().parameter, "matrix.identity");
}

// A rotation (eigenvalues e^{+-i theta}, on the unit circle) that Q does not see.
TEST(Dare, RefusesUnseenRotation) {
  const double t = 0.3;
  MatrixXd a(2, 2);
  a << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  auto sol = solveDare(a, MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2),
                       "test.rotation");
  ASSERT_FALSE(sol);
  EXPECT_EQ(sol.error().parameter, "test.rotation");
}

// An unstable mode that B cannot reach: no stabilising gain exists at all.
TEST(Dare, RefusesUnreachableUnstableMode) {
  MatrixXd a(2, 2), b(2, 1);
  a << 2.0, 0.0, 0.0, 0.5;
  b << 0.0, 1.0;
  auto sol = solveDare(a, b, MatrixXd::Identity(2, 2), scalar(1.0), "test.unreachable");
  ASSERT_FALSE(sol);
  EXPECT_EQ(sol.error().parameter, "test.unreachable");
}

}  // namespace
}  // namespace rstep
