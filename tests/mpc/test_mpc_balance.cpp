// The MPC as the walking engine's balance controller (mpc::MpcBalance) on the LIPM robot: it
// takes the engine's timing, refuses a sampling that is not whole frames, walks from the
// engine's estimate (not the plant's state) with its ZMP inside the feet, lands the steps where
// it planned them, stops and stands again, steps further after a push, and the dense and the
// structured solvers plan the same walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "kinematics_test_support.hpp"
#include "rstep/core/common/polygon.hpp"
#include "rstep/experiments/walk.hpp"
#include "rstep/mpc/mpc_balance.hpp"

namespace rstep::mpc {
namespace {

namespace ex = rstep::experiments;

struct MpcRun {
  ex::WalkResult result;
  std::shared_ptr<MpcSolveStatistics> statistics;
};

MpcRun walk(ex::WalkOptions options, MpcSolver solver = MpcSolver::kRiccati) {
  MpcRun run;
  run.statistics = std::make_shared<MpcSolveStatistics>();
  const auto statistics = run.statistics;
  options.balance = [solver, statistics] { return makeMpcBalance(solver, statistics); };
  options.reactive = false;
  auto walked = ex::runLipmWalk(test::naoV5(), EngineParameters{}, options);
  if (!walked) {
    ADD_FAILURE() << walked.error().message();
    return run;
  }
  run.result = std::move(walked).value();
  return run;
}

ex::WalkOptions forward(double duration) {
  ex::WalkOptions o;
  o.speed = {0.1, 0.0, 0.0};
  o.duration = duration;
  return o;
}

TEST(MpcBalance, TakesTheEnginesTimingAndRefusesASamplingOfPartFrames) {
  MpcBalance balance;
  ASSERT_FALSE(balance.initialize(EngineParameters{}));
  const EngineParameters e;
  const MpcParameters& p = balance.parameters();
  EXPECT_DOUBLE_EQ(p.step_period, e.walking.stepFrames() * e.preview.dt);
  EXPECT_DOUBLE_EQ(p.double_support, e.walking.doubleSupportFrames() * e.preview.dt);
  EXPECT_DOUBLE_EQ(p.com_height, e.preview.zc);
  EXPECT_DOUBLE_EQ(p.g, e.preview.g);
  EXPECT_EQ(p.solver, MpcSolver::kRiccati);
  // A 1 s horizon over 0.25 s steps previews at least 4 feet.
  EXPECT_GE(p.previewed_steps, 4);

  MpcBalanceOptions bad;
  bad.mpc.sampling_period = 0.015;
  MpcBalance refused(bad);
  const auto error = refused.initialize(EngineParameters{});
  ASSERT_TRUE(error);
  EXPECT_EQ(error->parameter, "mpc.sampling_period");
  // Through the engine: it refuses to initialise and names the same parameter.
  const auto engine =
      WalkingEngine::create(test::naoV5(), EngineParameters{}, std::make_unique<MpcBalance>(bad));
  ASSERT_FALSE(engine);
  EXPECT_EQ(engine.error().parameter, "mpc.sampling_period");
}

TEST(MpcBalance, WalksTheLipmRobotFromTheEnginesEstimate) {
  const MpcRun run = walk(forward(8.0));
  const ex::WalkResult& r = run.result;
  ASSERT_FALSE(r.rows.empty());
  EXPECT_FALSE(r.summary.fell) << r.summary.fall_time;
  // The MPC commanded every frame from its time origin on, and solved each time.
  std::int64_t external = 0;
  for (const ex::WalkRow& row : r.rows) {
    if ((row.signals.flags & kEngineExternalBalance) != 0) ++external;
    // Its ZMP stays inside the commanded soles (the plant's own test is the capture point).
    const EngineSignals& s = row.signals;
    EXPECT_LT(row.zmp_outside, 1e-3) << s.time;
  }
  EXPECT_GT(external, 600);
  EXPECT_EQ(run.statistics->solves, external);
  EXPECT_EQ(run.statistics->failed, 0);
  EXPECT_EQ(r.rows.back().signals.flags & kEngineExternalBalance, kEngineExternalBalance);
  // Forwards at about the requested speed over the last two seconds: the MPC tracks the
  // observer's velocity, which on this plant reads 12 % below the truth (docs/mpc.md, "On the
  // MuJoCo Nao": 0.14 m/s true for 0.1 asked).
  const ex::WalkRow& last = r.rows.back();
  const ex::WalkRow& before = r.rows[r.rows.size() - 201];
  const double speed =
      (last.com_true.x() - before.com_true.x()) / (last.signals.time - before.signals.time);
  EXPECT_NEAR(speed, 0.12, 0.03);
  // The landed steps keep the plan's limits: at least min_lateral_distance apart sideways.
  const WalkingParameters w;
  int steps = 0;
  for (std::size_t i = 1; i < r.footsteps.size(); ++i) {
    const Footstep& a = r.footsteps[i - 1];
    const Footstep& b = r.footsteps[i];
    if (!a.landing || !b.landing) continue;
    EXPECT_GE(std::abs(b.support_world.y - a.support_world.y), w.min_lateral_distance - 1e-9);
    EXPECT_LE(b.support_world.x - a.support_world.x, w.reach_x_max + 1e-9);
    ++steps;
  }
  EXPECT_GT(steps, 20);
}

TEST(MpcBalance, TheDenseAndTheStructuredSolverPlanTheSameWalk) {
  const MpcRun riccati = walk(forward(4.0), MpcSolver::kRiccati);
  const MpcRun dense = walk(forward(4.0), MpcSolver::kDense);
  ASSERT_EQ(riccati.result.rows.size(), dense.result.rows.size());
  double largest = 0;
  for (std::size_t k = 0; k < riccati.result.rows.size(); ++k) {
    largest = std::max(largest, (riccati.result.rows[k].signals.com_target -
                                 dense.result.rows[k].signals.com_target)
                                    .norm());
  }
  EXPECT_LT(largest, 1e-4);  // the interior point's tolerances, over 400 closed-loop frames
  EXPECT_EQ(dense.statistics->failed, 0);
}

TEST(MpcBalance, StopsAndTheEngineStandsAgain) {
  ex::WalkOptions o = forward(8.0);
  o.stop_time = 4.0;
  const MpcRun run = walk(o);
  const ex::WalkResult& r = run.result;
  ASSERT_FALSE(r.rows.empty());
  EXPECT_FALSE(r.summary.fell) << r.summary.fall_time;
  // The preview controller holds the robot standing after the last step.
  const ex::WalkRow& last = r.rows.back();
  EXPECT_EQ(last.signals.flags & kEngineExternalBalance, 0u);
  EXPECT_EQ(last.signals.state, WalkState::kStanding);
  EXPECT_LT(last.com_velocity_true.norm(), 0.01);
}

TEST(MpcBalance, StepsFurtherAfterAPushFromBehind) {
  ex::WalkOptions pushed = forward(7.0);
  pushed.pushes = {{sim::PushKind::kForce, 4.0, {20.0, 0.0}, 0.1}};  // 2 N s
  const MpcRun with = walk(pushed);
  const MpcRun without = walk(forward(7.0));
  ASSERT_FALSE(with.result.footsteps.empty());
  EXPECT_FALSE(with.result.summary.fell) << with.result.summary.fall_time;
  // The longest step after the push is longer than any step of the undisturbed walk.
  const auto longest = [](const ex::WalkResult& r, double after) {
    double best = 0;
    for (std::size_t i = 1; i < r.footsteps.size(); ++i) {
      const Footstep& b = r.footsteps[i];
      if (!b.landing || static_cast<double>(b.begin_frame) * 0.01 < after) continue;
      best = std::max(best, b.support_world.x - r.footsteps[i - 1].support_world.x);
    }
    return best;
  };
  EXPECT_GT(longest(with.result, 4.0), longest(without.result, 4.0) + 0.02);
}

}  // namespace
}  // namespace rstep::mpc
