// The structured solver (MpcSolver::kRiccati, riccati_ipm.hpp) on the same instances as the dense
// active-set solver and Ipopt: the QPs of pushed walks at 10 and 100 Hz, both size policies; and
// the MPC walking the LIPM plant at 100 Hz with it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "ipopt_reference.hpp"
#include "rstep/mpc/herdt_mpc.hpp"
#include "rstep/mpc/mpc_walk.hpp"
#include "sanitizer.hpp"

namespace rstep::mpc {
namespace {

struct Agreement {
  double cost = 0;         ///< max |f_riccati - f_ref| / max(1, |f_ref|)
  double point = 0;        ///< max 1/2 dv'H dv / max(1, |f_ref|)
  double zmp = 0;          ///< max difference of the planned ZMP over the horizon [m]
  double feet = 0;         ///< max difference of a variable foot [m]
  double infeasible = 0;   ///< max violation of the dense rows by the Riccati point
  double reported = 0;     ///< max |reported objective - objective evaluated at the point|
  int ipopt_compared = 0;  ///< instances also solved by Ipopt
  int instances = 0;
  int max_iterations = 0;
  double max_objective = 0;  ///< max |f| of the dense optimum (the walk stays bounded)
};

// The ZMP planned at the samples (both axes) by the dense variables v.
Eigen::VectorXd plannedZmp(const HerdtMpc& mpc, const Eigen::VectorXd& v, const Eigen::Vector3d& sx,
                           const Eigen::Vector3d& sy) {
  const int n = mpc.parameters().horizon;
  const int na = static_cast<int>(v.size()) / 2;
  const PredictionMatrices& pm = mpc.prediction();
  Eigen::VectorXd z(2 * n);
  z.head(n) = pm.pzs * sx + pm.pzu * v.segment(0, n);
  z.tail(n) = pm.pzs * sy + pm.pzu * v.segment(na, n);
  return z;
}

/// Walks the Riccati MPC along its own plan (pushed now and then) and compares every instance
/// with the dense solver, every `ipopt_every`-th also with Ipopt. `yaw_rate` [rad/s]: turning
/// (rotated ZMP and reachability rows, M7).
Agreement compareAlongWalk(MpcParameters p, int solves, int ipopt_every, bool turn_back,
                           double yaw_rate = 0) {
  p.solver = MpcSolver::kRiccati;
  HerdtMpc mpc = HerdtMpc::create(p).value();
  QpSolver dense(p.qp);
  dense.reserve(2 * (p.horizon + 8), 16, 4 * p.horizon + 64);
  Agreement a;
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();
  const double t_s = p.sampling_period;
  const int per_push = std::max(1, static_cast<int>(std::lround(1.1 / t_s)));
  Eigen::VectorXd v;
  for (int k = 0; k < solves; ++k) {
    const double t = k * t_s;
    const Eigen::Vector2d vref =
        turn_back && t > 2.0 ? Eigen::Vector2d(-0.05, 0.05) : Eigen::Vector2d(0.1, 0.0);
    const MpcSolveInfo info = mpc.solve(t, sx, sy, vref, true, yaw_rate);
    const std::string what = std::string(toString(p.size_policy)) + " T=" + std::to_string(t_s) +
                             " solve " + std::to_string(k);
    EXPECT_EQ(info.qp.status, QpStatus::kOptimal) << what;
    if (info.qp.status != QpStatus::kOptimal) return a;
    a.max_iterations = std::max(a.max_iterations, info.qp.iterations);
    a.max_objective = std::max(a.max_objective, std::abs(info.qp.objective));
    const QpProblem& qp = mpc.denseProblem();
    const QpInfo ref = dense.solve(qp);
    EXPECT_EQ(ref.status, QpStatus::kOptimal) << what;
    mpc.planAsQpVariables(v);
    const double scale = std::max(1.0, std::abs(ref.objective));
    const double f = 0.5 * v.dot(qp.hessian() * v) + qp.gradient().dot(v);
    a.reported = std::max(a.reported, std::abs(f - info.qp.objective));
    a.cost = std::max(a.cost, std::abs(info.qp.objective - ref.objective) / scale);
    const Eigen::VectorXd dv = v - dense.x();
    a.point = std::max(a.point, 0.5 * dv.dot(qp.hessian() * dv) / scale);
    a.zmp = std::max(
        a.zmp,
        (plannedZmp(mpc, v, sx, sy) - plannedZmp(mpc, dense.x(), sx, sy)).cwiseAbs().maxCoeff());
    const int n = p.horizon;
    const int nf = info.variable_feet;
    for (int j = 0; j < nf; ++j) {
      a.feet = std::max(a.feet, std::abs(v(n + j) - dense.x()(n + j)));
      a.feet = std::max(a.feet, std::abs(v(2 * n + nf + j) - dense.x()(2 * n + nf + j)));
    }
    if (qp.inequalities() > 0) {
      a.infeasible = std::max(a.infeasible, (qp.ineqMatrix() * v - qp.ineqVector()).maxCoeff());
    }
    if (qp.equalities() > 0) {
      a.infeasible =
          std::max(a.infeasible, (qp.eqMatrix() * v - qp.eqVector()).cwiseAbs().maxCoeff());
    }
    if (ipopt_every > 0 && k % ipopt_every == 0) {
      const test::IpoptResult ip = test::solveWithIpopt(qp);
      EXPECT_TRUE(ip.solved) << what << ": Ipopt status " << ip.status;
      const double s = std::max(1.0, std::abs(ip.objective));
      a.cost = std::max(a.cost, std::abs(info.qp.objective - ip.objective) / s);
      ++a.ipopt_compared;
    }
    ++a.instances;
    const Eigen::Vector2d jerk = mpc.jerkAt(t);
    sx = integrateJerk(sx, jerk.x(), t_s);
    sy = integrateJerk(sy, jerk.y(), t_s);
    if (k % per_push == per_push / 2) sx(1) += (k / per_push % 2 == 0 ? 0.1 : -0.1);
  }
  return a;
}

void expectAgreement(const Agreement& a, const std::string& what) {
  EXPECT_LE(a.cost, 1e-8) << what;
  EXPECT_LE(a.point, 1e-8) << what;
  EXPECT_LE(a.reported, 1e-10) << what;
  EXPECT_LE(a.infeasible, 1e-9) << what;
  EXPECT_LE(a.zmp, 1e-5) << what;
  std::cout << what << ": " << a.instances << " instances (" << a.ipopt_compared
            << " with Ipopt), cost " << a.cost << ", H-norm " << a.point << ", ZMP " << a.zmp
            << " m, feet " << a.feet << " m, violation " << a.infeasible << ", reported "
            << a.reported << ", max IPM iterations " << a.max_iterations << ", max |f| "
            << a.max_objective << "\n";
  EXPECT_LT(a.max_objective, 100.0) << what;  // a walk, not a fall
}

TEST(RiccatiMpc, MatchesDenseAndIpoptAt10Hz) {
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    MpcParameters p;
    p.size_policy = policy;
    const Agreement a = compareAlongWalk(p, 80, test::ipoptEvery(), true);
    EXPECT_EQ(a.instances, 80);
    expectAgreement(a, std::string("10 Hz ") + toString(policy));
  }
}

TEST(RiccatiMpc, MatchesDenseAndIpoptAt100Hz) {
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    MpcParameters p;
    p.size_policy = policy;
    p.sampling_period = 0.01;
    p.horizon = 160;
    const int solves = test::kSanitized ? 20 : 250;  // 2.5 s: three stance changes
    const Agreement a = compareAlongWalk(p, solves, test::kSanitized ? 0 : 125, true);
    EXPECT_EQ(a.instances, solves);
    expectAgreement(a, std::string("100 Hz ") + toString(policy));
  }
}

// Turning at 0.3 rad/s (0.24 rad per step): the rotated rows, the rotated and shifted reachable
// polygons and the sliding frame of the double support (at 100 Hz) give the same optimum. At
// 10 Hz 4.5 s (five stance changes): later the kicked open-loop walk falls (cost 5e5), where
// the interior point stops with kNotConvex.
TEST(RiccatiMpc, MatchesDenseAndIpoptTurning) {
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    MpcParameters p;
    p.size_policy = policy;
    const Agreement a = compareAlongWalk(p, 45, test::ipoptEvery(), true, -0.3);
    EXPECT_EQ(a.instances, 45);
    expectAgreement(a, std::string("turning 10 Hz ") + toString(policy));
  }
  MpcParameters p;
  p.sampling_period = 0.01;
  p.horizon = 160;
  const int solves = test::kSanitized ? 20 : 180;  // 1.8 s: two stance changes
  const Agreement a = compareAlongWalk(p, solves, test::kSanitized ? 0 : 90, false, -0.3);
  EXPECT_EQ(a.instances, solves);
  expectAgreement(a, "turning 100 Hz fixed");
}

TEST(RiccatiMpc, ParametersNameTheIpmSettings) {
  MpcParameters p;
  p.ipm.max_iterations = 0;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->parameter, "mpc.ipm.max_iterations");
  p = {};
  p.ipm.dual = 0;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->parameter, "mpc.ipm.dual");
  EXPECT_STREQ(toString(MpcSolver::kRiccati), "riccati");
}

TEST(RiccatiMpc, WalksTheLipmPlantAt100Hz) {
  MpcWalkOptions o;
  o.velocity = {0.1, 0.0};
  o.duration = test::kSanitized ? 1.0 : 6.0;
  o.mpc.sampling_period = 0.01;
  o.mpc.horizon = 160;
  o.mpc.solver = MpcSolver::kRiccati;
  o.solve_period = 0.01;
  o.pushes.push_back({sim::PushKind::kImpulse, 1.6, {1.0, 0.0}, 0.0});
  const auto r = runMpcWalk(o);
  ASSERT_TRUE(r.hasValue()) << r.error().message();
  const MpcWalkSummary& s = r->summary;
  EXPECT_FALSE(s.fell);
  EXPECT_EQ(s.failed_solves, 0);
  EXPECT_LT(s.max_zmp_violation, 1e-9);
  if (!test::kSanitized) {
    EXPECT_EQ(s.steps, 6);
    EXPECT_NEAR(s.mean_velocity_world.x(), 0.1, 0.01);
    EXPECT_NEAR(s.mean_velocity_world.y(), 0.0, 0.01);
  }
  // The same walk as the dense solver's over its first second (100 solves each).
  MpcWalkOptions d = o;
  d.duration = 1.0;
  d.mpc.solver = MpcSolver::kDense;
  MpcWalkOptions q = d;
  q.mpc.solver = MpcSolver::kRiccati;
  const auto a = runMpcWalk(d);
  const auto b = runMpcWalk(q);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->frames.size(), b->frames.size());
  double com = 0;
  for (std::size_t k = 0; k < a->frames.size(); ++k) {
    com = std::max(com, (a->frames[k].com_world - b->frames[k].com_world).norm());
  }
  EXPECT_LT(com, 1e-6);
  ASSERT_EQ(a->footsteps.size(), b->footsteps.size());
  for (std::size_t k = 0; k < a->footsteps.size(); ++k) {
    EXPECT_LT((a->footsteps[k].ankle_world - b->footsteps[k].ankle_world).norm(), 1e-4) << k;
  }
}

}  // namespace
}  // namespace rstep::mpc
