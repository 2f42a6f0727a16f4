// The MPC (Herdt et al. 2010, mpc/src/herdt_mpc.cpp): prediction matrices against their closed
// forms and against the integrator, parameter errors, short horizons, and its QPs (of a pushed
// walk) against Ipopt. Its walks on the LIPM plant are in test_mpc_walk.cpp.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ipopt_reference.hpp"
#include "qp_test_support.hpp"
#include "rstep/mpc/herdt_mpc.hpp"
#include "rstep/mpc/mpc_walk.hpp"
#include "sanitizer.hpp"

namespace rstep::mpc {
namespace {

TEST(MpcPrediction, MatchesTheClosedForms) {
  const double t = 0.1;
  const double hg = 0.26 / 9.81;
  const PredictionMatrices m = predictionMatrices(16, t, hg);
  for (int i = 1; i <= 16; ++i) {
    EXPECT_DOUBLE_EQ(m.pzs(i - 1, 0), 1.0);
    EXPECT_DOUBLE_EQ(m.pzs(i - 1, 1), i * t);
    EXPECT_DOUBLE_EQ(m.pzs(i - 1, 2), i * i * t * t / 2 - hg);
    EXPECT_DOUBLE_EQ(m.pvs(i - 1, 2), i * t);
    for (int j = 1; j <= 16; ++j) {
      const double d = i - j;
      const double pzu = j <= i ? (3 * d * d + 3 * d + 1) * t * t * t / 6 - t * hg : 0.0;
      EXPECT_NEAR(m.pzu(i - 1, j - 1), pzu, 1e-15) << i << "," << j;
      const double pvu = j <= i ? (1 + 2 * d) * t * t / 2 : 0.0;
      EXPECT_NEAR(m.pvu(i - 1, j - 1), pvu, 1e-15) << i << "," << j;
    }
  }
}

TEST(MpcPrediction, MatchesTheIntegratedJerks) {
  // Z = Pzs x + Pzu U and C' = Pvs x + Pvu U are what integrating the jerks gives.
  const double t = 0.05;
  const double hg = 0.3;
  const int n = 12;
  const PredictionMatrices m = predictionMatrices(n, t, hg);
  Eigen::Vector3d x(0.1, -0.2, 0.7);
  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) u(i) = std::sin(1.3 * i) - 0.2 * i;
  const Eigen::VectorXd z = m.pzs * x + m.pzu * u;
  const Eigen::VectorXd v = m.pvs * x + m.pvu * u;
  Eigen::Vector3d s = x;
  for (int i = 0; i < n; ++i) {
    s = integrateJerk(s, u(i), t);
    EXPECT_NEAR(z(i), s(0) - hg * s(2), 1e-12);
    EXPECT_NEAR(v(i), s(1), 1e-12);
  }
}

TEST(MpcParameters, BadValuesNameTheParameter) {
  auto message = [](const MpcParameters& p) {
    const auto e = validate(p);
    return e ? e->message() : std::string("accepted");
  };
  MpcParameters p;
  EXPECT_EQ(validate(p), std::nullopt);
  p.horizon = 0;
  EXPECT_EQ(message(p).rfind("mpc.horizon = 0:", 0), 0u) << message(p);
  p = {};
  p.alpha = -1;
  EXPECT_EQ(message(p).rfind("mpc.alpha = -1:", 0), 0u) << message(p);
  p = {};
  p.beta = -1e-6;
  EXPECT_EQ(message(p).rfind("mpc.beta", 0), 0u) << message(p);
  p = {};
  p.gamma = 0;
  EXPECT_EQ(message(p).rfind("mpc.gamma = 0:", 0), 0u) << message(p);
  p = {};
  p.reachable = {{0, 0}, {0.1, 0}, {0.2, 0}};  // collinear: no area
  EXPECT_NE(message(p).find("mpc.reachable"), std::string::npos) << message(p);
  EXPECT_NE(message(p).find("empty"), std::string::npos) << message(p);
  p = {};
  p.reachable.clear();
  EXPECT_EQ(message(p).rfind("mpc.reachable", 0), 0u) << message(p);
  p = {};
  p.zmp_margin = 0.05;  // the foot is 0.088 wide: no ZMP region left
  EXPECT_EQ(message(p).rfind("mpc.zmp_margin", 0), 0u) << message(p);
  p = {};
  p.foot.front = 0;
  EXPECT_EQ(message(p).rfind("mpc.foot.front", 0), 0u) << message(p);
  p = {};
  p.max_step_yaw = -0.1;
  EXPECT_EQ(message(p).rfind("mpc.max_step_yaw = -0.1:", 0), 0u) << message(p);
  p = {};
  p.previewed_steps = 1;  // 1.6 s of horizon reach 2 steps of 0.8 s
  EXPECT_EQ(message(p).rfind("mpc.previewed_steps = 1:", 0), 0u) << message(p);
  p = {};
  p.sampling_period = 0;
  EXPECT_FALSE(HerdtMpc::create(p).hasValue());
  EXPECT_EQ(HerdtMpc::create(p).error().parameter, "mpc.sampling_period");

  MpcWalkOptions o;
  o.solve_period = 0.015;
  ASSERT_TRUE(validate(o).has_value());
  EXPECT_EQ(validate(o)->parameter, "walk.solve_period");
}

TEST(MpcQp, ShortHorizonsStaySolvable) {
  // Horizons shorter than a step: feet that no sample reaches (and pinned ones) keep the
  // Hessian definite in both policies.
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    for (const int horizon : {1, 2, 3, 5}) {
      MpcParameters p;
      p.size_policy = policy;
      p.horizon = horizon;
      p.previewed_steps = 1;
      p.freeze_samples = std::min(2, horizon);
      auto created = HerdtMpc::create(p);
      ASSERT_TRUE(created) << created.error().message();
      HerdtMpc mpc = std::move(created).value();
      Eigen::Vector3d sx = Eigen::Vector3d::Zero();
      Eigen::Vector3d sy = Eigen::Vector3d::Zero();
      for (int k = 0; k < 30; ++k) {
        const MpcSolveInfo info = mpc.solve(0.1 * k, sx, sy, {0.0, 0.0}, true);
        EXPECT_NE(info.qp.status, QpStatus::kNotConvex) << horizon << " " << k;
      }
    }
  }
}

TEST(MpcQp, MatchesIpoptOnRealInstances) {
  // The QPs of a pushed walk, both policies, some solved warm: against Ipopt.
  int instances = 0;
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    MpcParameters p;
    p.size_policy = policy;
    p.g = 9.8;
    auto created = HerdtMpc::create(p);
    ASSERT_TRUE(created);
    HerdtMpc mpc = std::move(created).value();
    Eigen::Vector3d sx = Eigen::Vector3d::Zero();
    Eigen::Vector3d sy = Eigen::Vector3d::Zero();
    for (int k = 0; k < 150; ++k) {
      const double t = 0.1 * k;
      const MpcSolveInfo info = mpc.solve(t, sx, sy, {0.1, 0.0}, k % 2 == 0);
      ASSERT_EQ(info.qp.status, QpStatus::kOptimal) << k;
      const std::string what = std::string(toString(policy)) + " solve " + std::to_string(k);
      test::expectKkt(mpc.problem(), mpc.solver(), what.c_str());
      if (k % test::ipoptEvery() == 0) {
        test::expectSameAsIpopt(mpc.problem(), info.qp, mpc.solver(), what.c_str());
      }
      ++instances;
      // Follow the plan (the model is exact), with a push now and then.
      for (int f = 0; f < 10; ++f) {
        const Eigen::Vector2d jerk = mpc.jerkAt(t + 0.01 * f);
        sx = integrateJerk(sx, jerk.x(), 0.01);
        sy = integrateJerk(sy, jerk.y(), 0.01);
      }
      if (k % 37 == 20) sx(1) += (k % 2 == 0 ? 0.1 : -0.1);
    }
  }
  EXPECT_EQ(instances, 300);
}

}  // namespace
}  // namespace rstep::mpc
