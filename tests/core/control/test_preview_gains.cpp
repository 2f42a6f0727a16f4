// computePreviewGains: properties (closed loop, scaling invariance, recursions, eq. 26), golden
// values (the paper's published example, the authors' robot set), and refusal of every invalid
// parameter.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "rstep/core/control/dare.hpp"
#include "rstep/core/control/preview_gains.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

using test::relTol;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Reference gains of the Nao2012 set of the paper's published example (section VI-A).
TEST(Gains, Nao2012MatchesReferenceValues) {
  const PreviewGains& g = test::nao2012Gains();
  constexpr double kRel = 1e-9;
  EXPECT_NEAR(g.gi, -94.215686369793, relTol(94.215686369793, kRel));
  EXPECT_NEAR(g.gx(0), -3563.7824510997, relTol(3563.7824510997, kRel));
  EXPECT_NEAR(g.gx(1), -580.4767387348, relTol(580.4767387348, kRel));
  EXPECT_NEAR(g.gx(2), 306.1393378686, relTol(306.1393378686, kRel));

  ASSERT_EQ(g.gd.size(), 100);
  const double gd[] = {94.2156863698, 182.981641951, 172.397498758, 162.425526047, 153.030370115};
  for (int j = 1; j <= 5; ++j) {
    EXPECT_NEAR(g.gd(j - 1), gd[j - 1], relTol(gd[j - 1], kRel)) << "Gd_" << j;
  }
  EXPECT_NEAR(g.gd(49), 10.47920237, relTol(10.47920237, kRel)) << "Gd_50";
  EXPECT_NEAR(g.gd(99), 0.5327157772, relTol(0.5327157772, kRel)) << "Gd_100";
  EXPECT_NEAR(g.gd.sum(), 3248.96612126, relTol(3248.96612126, kRel)) << "sum of Gd";

  Eigen::Matrix<double, 3, 2> l;
  l << 0.631164332, -0.001672612143, 1.072911169, -0.3762036123, -0.0002409964393, 0.6180338085;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(g.l(i, j), l(i, j), relTol(l(i, j), kRel)) << "L(" << i << "," << j << ")";
    }
  }

  struct GeRow {
    int t0;
    double v[3];
  };
  const GeRow ge[] = {
      {2, {1.0968973877, 0.17866506361, -0.034449005413}},
      {3, {1.1296559029, 0.18400084277, -0.035477814746}},
      {4, {1.1992125564, 0.19533038375, -0.037662301241}},
      {51, {20.660833955, 3.3652821625, -0.64887125153}},
      {100, {3245.2981718, 528.60131751, -101.92137892}},
      {101, {6689.8383786, 1089.6556167, -210.10012523}},
  };
  ASSERT_EQ(g.ge_table.rows(), 100);
  for (const GeRow& row : ge) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(g.ge(row.t0)(i), row.v[i], relTol(row.v[i], kRel))
          << "Ge(" << row.t0 << ")(" << i << ")";
    }
  }
}

TEST(Gains, Nao2012ClosedLoopsAreStableAndSolutionsAccurate) {
  const PreviewGains& g = test::nao2012Gains();
  EXPECT_LT(g.spectral_radius, 1.0);
  EXPECT_NEAR(g.spectral_radius, 0.9422, 5e-5);
  EXPECT_LT(g.observer_spectral_radius, 1.0);
  EXPECT_LT(g.residual, 1e-12);
  EXPECT_LT(g.observer_residual, 1e-12);

  // Recomputed here: Ac = At - Bt K At from P, and A0 - L Cm.
  const test::Augmented s = test::augmented(g.parameters);
  const Eigen::MatrixXd p = g.p;
  EXPECT_LT(test::dareResidual(s.at, s.bt, s.qt, s.r, p), 1e-12);
  const double sbt = s.r(0, 0) + (s.bt.transpose() * p * s.bt)(0, 0);
  const Eigen::MatrixXd k = s.bt.transpose() * p / sbt;
  const Eigen::MatrixXd ac = s.at - s.bt * k * s.at;
  EXPECT_NEAR(Eigen::EigenSolver<Eigen::MatrixXd>(ac).eigenvalues().cwiseAbs().maxCoeff(),
              g.spectral_radius, 1e-12);
  const test::Lipm m = test::lipm(9.8, 0.26, 0.01);
  const Eigen::Matrix3d ao = m.a0 - g.l * m.cm;
  EXPECT_NEAR(Eigen::EigenSolver<Eigen::Matrix3d>(ao).eigenvalues().cwiseAbs().maxCoeff(),
              g.observer_spectral_radius, 1e-12);
}

// The observer gain with the CoM velocity measured (Cm = I, weights ro and rv) solves its own
// Riccati equation, is stable, and trusts the velocity less as rv grows; rv > 0 is required.
TEST(Gains, VelocityObserverGainSolvesItsRiccatiEquationAndFollowsRv) {
  PreviewParameters p;
  p.ql = Eigen::Vector3d(1.0, 1000.0, 1.0).asDiagonal();
  double previous = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 3, 2> l_paper = Eigen::Matrix<double, 3, 2>::Zero();
  for (const double rv : {1.0, 1000.0, 1e6}) {
    p.rv = rv;
    auto g = computePreviewGains(p);
    ASSERT_TRUE(g) << g.error().message();
    const test::Lipm m = test::lipm(9.8, 0.26, 0.01);
    // Dual DARE: X = A X A^T - A X (X + R)^-1 X A^T + Ql, L = A X (X + R)^-1 (Cm = I).
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    r(1, 1) = rv;
    const Eigen::Matrix3d a0t = m.a0.transpose();
    auto x = solveDare(a0t, Eigen::Matrix3d::Identity(), p.ql, r, "test");
    ASSERT_TRUE(x);
    EXPECT_LT((g->l_velocity - x->k.transpose()).norm(), 1e-9 * g->l_velocity.norm());
    EXPECT_LT(test::dareResidual(a0t, Eigen::Matrix3d::Identity(), p.ql, r, x->x), 1e-10);
    const Eigen::Matrix3d ao = m.a0 - g->l_velocity;
    EXPECT_LT(Eigen::EigenSolver<Eigen::Matrix3d>(ao).eigenvalues().cwiseAbs().maxCoeff(), 1.0)
        << "rv " << rv;
    EXPECT_LT(std::abs(g->l_velocity(1, 1)), previous) << "rv " << rv;
    previous = std::abs(g->l_velocity(1, 1));
    // The paper's L does not depend on rv.
    if (rv == 1.0) l_paper = g->l;
    EXPECT_EQ(g->l, l_paper) << "rv " << rv;
  }
  p.rv = 0.0;
  auto refused = computePreviewGains(p);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().parameter, "preview.rv");
}

// Gi = K It, Gx = K Ft and Gd_j = -(R + Bt^T P Bt)^-1 Bt^T (Ac^T)^(j-1) P It (the preview gains of
// (5) with the recursion unrolled), recomputed from P with explicit matrix powers.
TEST(Gains, ControllerGainsFollowFromRiccatiSolution) {
  const PreviewGains& g = test::nao2012Gains();
  const test::Augmented s = test::augmented(g.parameters);
  const Eigen::MatrixXd p = g.p;
  const double sbt = s.r(0, 0) + (s.bt.transpose() * p * s.bt)(0, 0);
  const Eigen::MatrixXd k = s.bt.transpose() * p / sbt;  // 1 x 4
  const Eigen::Vector4d it(1, 0, 0, 0);
  EXPECT_NEAR(g.gi, (k * it)(0), relTol(g.gi, 1e-12));
  EXPECT_LT(test::relDiff(g.gx, k * s.ft), 1e-12);
  const Eigen::MatrixXd act = (s.at - s.bt * k * s.at).transpose();
  for (int j : {1, 2, 3, 10, 50, 99, 100}) {
    Eigen::MatrixXd power = Eigen::MatrixXd::Identity(4, 4);
    for (int i = 1; i < j; ++i) power = power * act;
    const double gd = -(s.bt.transpose() * power * p * it)(0) / sbt;
    EXPECT_NEAR(g.gd(j - 1), gd, relTol(gd, 1e-10)) << "Gd_" << j;
  }
}

// Eq. (26), recomputed: Ge(t0) = C (A0 - b Gi C - b Gx) / (C b sum_{i=t0-1..N} Gd_i).
TEST(Gains, GeMatchesEquation26ForEveryT0) {
  const PreviewGains& g = test::nao2012Gains();
  const test::Lipm m = test::lipm(9.8, 0.26, 0.01);
  const int n = g.preview();
  const Eigen::RowVector3d numerator = m.c * (m.a0 - m.b * g.gi * m.c - m.b * g.gx);
  const double cb = m.c * m.b;
  for (int t0 = 2; t0 <= n + 1; ++t0) {
    const double tail = g.gd.segment(t0 - 2, n - t0 + 2).sum();  // Gd_{t0-1} .. Gd_N
    const Eigen::RowVector3d ge = numerator / (cb * tail);
    EXPECT_LT(test::relDiff(g.ge(t0), ge), 1e-12) << "t0 = " << t0;
  }
  // Ge grows with t0 (eq. 26): a step far ahead needs a larger shift.
  for (int t0 = 3; t0 <= n + 1; ++t0) EXPECT_GT(g.ge(t0).norm(), g.ge(t0 - 1).norm());
}

// Only the ratios of Qe, Qx and R matter.
TEST(Gains, UnchangedWhenWeightsScaledTogether) {
  const PreviewGains& ref = test::nao2012Gains();
  for (double scale : {1e-3, 1e3, 1e6}) {
    SCOPED_TRACE("scale = " + std::to_string(scale));
    PreviewParameters p = test::nao2012();
    p.qe *= scale;
    p.qx *= scale;
    p.r *= scale;
    auto g = computePreviewGains(p);
    ASSERT_TRUE(g) << g.error().message();
    EXPECT_NEAR(g->gi, ref.gi, relTol(ref.gi, 1e-9));
    EXPECT_LT(test::relDiff(g->gx, ref.gx), 1e-9);
    EXPECT_LT(test::relDiff(g->gd, ref.gd), 1e-9);
    for (int j : {0, 1, 49, 99}) EXPECT_NEAR(g->gd(j), ref.gd(j), relTol(ref.gd(j), 1e-9));
    for (int t0 : {2, 3, 51, 100, 101}) EXPECT_LT(test::relDiff(g->ge(t0), ref.ge(t0)), 1e-9);
    EXPECT_LT(test::relDiff(g->l, ref.l), 1e-12);
    EXPECT_LT(test::relDiff(g->p / scale, ref.p), 1e-9) << "P scales with the weights";
    EXPECT_NEAR(g->spectral_radius, ref.spectral_radius, 1e-12);
  }
}

// The authors' robot set (their released engine): to the digits published with it.
TEST(Gains, AuthorsRobotSetMatchesPublishedDigits) {
  PreviewParameters p = test::nao2012();
  p.preview = 50;
  p.qe = 0.4;
  p.qx = 0.8;
  p.r = 1e-10;
  auto g = computePreviewGains(p);
  ASSERT_TRUE(g) << g.error().message();
  EXPECT_NEAR(g->gi, -47.108, 0.0005);
  EXPECT_NEAR(g->gx(0), -1884.96, 0.005);
  EXPECT_NEAR(g->gx(1), -307.03, 0.005);
  EXPECT_NEAR(g->gx(2), 209.03, 0.005);
  EXPECT_EQ(g->gd.size(), 50);
  EXPECT_EQ(g->ge_table.rows(), 50);
  EXPECT_LT(g->spectral_radius, 1.0);
  EXPECT_LT(g->residual, 1e-12);
}

// ---- Invalid parameters -------------------------------------------------------------------

struct InvalidCase {
  std::string what;
  std::function<void(PreviewParameters&)> mutate;
  std::string parameter;
  std::string value;  // Error::value must contain this
};

std::vector<InvalidCase> invalidCases() {
  std::vector<InvalidCase> c;
  const auto scalarCases = [&](const std::string& name, double PreviewParameters::*field,
                               std::vector<std::pair<double, std::string>> values) {
    for (const auto& [v, text] : values) {
      c.push_back({name + " = " + text, [field, v = v](PreviewParameters& p) { p.*field = v; },
                   name, text});
    }
  };
  scalarCases("preview.zc", &PreviewParameters::zc,
              {{0.0, "0"}, {-0.26, "-0.26"}, {kNan, "nan"}, {kInf, "inf"}, {-kInf, "-inf"}});
  scalarCases("preview.dt", &PreviewParameters::dt,
              {{0.0, "0"}, {-0.01, "-0.01"}, {kNan, "nan"}, {kInf, "inf"}});
  scalarCases("preview.g", &PreviewParameters::g,
              {{0.0, "0"}, {-9.8, "-9.8"}, {kNan, "nan"}, {kInf, "inf"}});
  scalarCases("preview.r", &PreviewParameters::r,
              {{0.0, "0"}, {-1e-10, "-1e-10"}, {kNan, "nan"}, {kInf, "inf"}});
  scalarCases("preview.qe", &PreviewParameters::qe, {{-10.0, "-10"}, {kNan, "nan"}, {kInf, "inf"}});
  scalarCases("preview.qx", &PreviewParameters::qx,
              {{-1e-10, "-1e-10"}, {kNan, "nan"}, {kInf, "inf"}});
  for (int n : {1, 0, -5, 100001}) {
    c.push_back({"preview.preview = " + std::to_string(n),
                 [n](PreviewParameters& p) { p.preview = n; }, "preview.preview",
                 std::to_string(n)});
  }
  c.push_back(
      {"ql not symmetric", [](PreviewParameters& p) { p.ql(0, 1) = 0.5; }, "preview.ql", "0.5"});
  c.push_back({"ql not PSD", [](PreviewParameters& p) { p.ql(1, 1) = -1.0; }, "preview.ql", "-1"});
  c.push_back({"ql nan", [](PreviewParameters& p) { p.ql(2, 2) = kNan; }, "preview.ql", "nan"});
  c.push_back({"ql inf", [](PreviewParameters& p) { p.ql(0, 2) = p.ql(2, 0) = kInf; }, "preview.ql",
               "inf"});
  c.push_back(
      {"ro singular", [](PreviewParameters& p) { p.ro(1, 1) = 0.0; }, "preview.ro", "[1 0; 0 0]"});
  c.push_back(
      {"ro indefinite", [](PreviewParameters& p) { p.ro(0, 0) = -2.0; }, "preview.ro", "-2"});
  c.push_back(
      {"ro not symmetric", [](PreviewParameters& p) { p.ro(1, 0) = 0.3; }, "preview.ro", "0.3"});
  c.push_back({"ro nan", [](PreviewParameters& p) { p.ro(0, 0) = kNan; }, "preview.ro", "nan"});
  c.push_back({"ro inf", [](PreviewParameters& p) { p.ro(1, 1) = kInf; }, "preview.ro", "inf"});
  return c;
}

TEST(Gains, EveryInvalidParameterIsRefusedWithItsNameAndValue) {
  for (const InvalidCase& c : invalidCases()) {
    SCOPED_TRACE(c.what);
    PreviewParameters p = test::nao2012();
    c.mutate(p);
    const std::optional<Error> v = validate(p);
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->parameter, c.parameter);
    EXPECT_NE(v->value.find(c.value), std::string::npos) << "value: " << v->value;
    EXPECT_FALSE(v->allowed.empty());
    EXPECT_EQ(v->message(), v->parameter + " = " + v->value + ": " + v->allowed);

    auto g = computePreviewGains(p);
    ASSERT_FALSE(g);
    EXPECT_EQ(g.error().parameter, c.parameter);
    EXPECT_EQ(g.error().value, v->value);
  }
}

TEST(Gains, ValidParametersPassValidation) {
  EXPECT_FALSE(validate(test::nao2012()).has_value());
  PreviewParameters p = test::nao2012();
  p.preview = 2;  // the smallest preview
  p.qx = 0.0;     // qx = 0 is allowed (the integrator sees the ZMP)
  p.ql = Eigen::Vector3d(1, 1, 1).asDiagonal();
  EXPECT_FALSE(validate(p).has_value());
  auto g = computePreviewGains(p);
  ASSERT_TRUE(g) << g.error().message();
  EXPECT_EQ(g->ge_table.rows(), 2);
  EXPECT_LT(g->spectral_radius, 1.0);
}

// qe = 0 passes validate() (docs/parameters.md: >= 0) but leaves the integrator mode of the
// augmented system unpenalised: the DARE has no stabilising solution and the weights are
// refused by name (the value is then the reason, a closed-loop eigenvalue on the unit circle).
TEST(Gains, QeZeroIsRefusedNamingTheWeights) {
  PreviewParameters p = test::nao2012();
  p.qe = 0.0;
  p.qx = 1.0;
  auto g = computePreviewGains(p);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().parameter.find("preview.qe"), std::string::npos) << g.error().message();
  EXPECT_FALSE(g.error().value.empty());
}

// Ql PSD but blind to the ZMP mode of A0 (an eigenvalue 1): no stabilising observer.
TEST(Gains, ObserverWeightBlindToZmpModeIsRefused) {
  PreviewParameters p = test::nao2012();
  p.ql = Eigen::Vector3d(1, 1, 0).asDiagonal();
  EXPECT_FALSE(validate(p).has_value());
  auto g = computePreviewGains(p);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().parameter.find("preview.ql"), std::string::npos) << g.error().message();
}

}  // namespace
}  // namespace rstep
