// The MPC as the walking engine's balance controller on the MuJoCo Nao (the engine's sensors and
// observer, data/engine/mujoco.yaml): it walks forward and turns in place for 20 s, solving
// every frame, and survives a short push from the front through the walk API.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mujoco_test_support.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/experiments/mujoco_walk.hpp"
#include "rstep/mpc/mpc_balance.hpp"

namespace rstep::test {
namespace {

namespace ex = rstep::experiments;

struct MpcWalk {
  ex::MujocoWalkResult result;
  std::shared_ptr<mpc::MpcSolveStatistics> statistics;
};

MpcWalk mpcWalk(ex::MujocoWalkOptions options) {
  auto loaded =
      config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + "/data/engine/mujoco.yaml");
  if (!loaded) {
    ADD_FAILURE() << loaded.error().message();
    return {};
  }
  MpcWalk run;
  run.statistics = std::make_shared<mpc::MpcSolveStatistics>();
  const auto statistics = run.statistics;
  options.balance = [statistics] {
    return mpc::makeMpcBalance(mpc::MpcSolver::kRiccati, statistics);
  };
  options.reactive = false;
  auto result = ex::runMujocoWalk(naoV5(), *loaded, options);
  if (!result) {
    ADD_FAILURE() << result.error().message();
    return run;
  }
  run.result = std::move(result).value();
  return run;
}

/// A 20 s walk at `speed`: it does not fall and every solve succeeds.
MpcWalk twentySeconds(const Eigen::Vector3d& speed) {
  ex::MujocoWalkOptions o;
  o.speed = speed;
  o.duration = 20.0;
  MpcWalk run = mpcWalk(o);
  const ex::WalkSummary& s = run.result.summary.walk;
  EXPECT_FALSE(run.result.rows.empty());
  EXPECT_FALSE(s.fell) << s.fall_time << " s: " << s.fall_reason;
  EXPECT_DOUBLE_EQ(s.duration, 20.0);
  EXPECT_EQ(run.statistics->failed, 0);
  return run;
}

TEST(MujocoMpc, WalksForwardForTwentySecondsWithoutFalling) {
  const MpcWalk run = twentySeconds({0.1, 0.0, 0.0});
  const ex::WalkSummary& s = run.result.summary.walk;
  ASSERT_FALSE(run.result.rows.empty());
  // The MPC commanded from its start to the end and every solve succeeded.
  std::int64_t external = 0;
  for (const ex::WalkRow& row : run.result.rows) {
    if ((row.signals.flags & kEngineExternalBalance) != 0) ++external;
  }
  EXPECT_GT(external, 1800);
  EXPECT_EQ(run.statistics->solves, external);
  EXPECT_GT(s.steps, 70);
  // It walks forwards, slower than asked and drifting sideways by about 1.5 cm/s (docs/mpc.md,
  // "On the MuJoCo Nao"): mostly forwards.
  const ex::WalkRow& last = run.result.rows.back();
  EXPECT_GT(last.com_true.x(), 0.5);
  EXPECT_LT(std::abs(last.com_true.y()), 0.5 * last.com_true.x());
}

TEST(MujocoMpc, TurnsInPlaceForTwentySecondsWithoutFalling) {
  const MpcWalk run = twentySeconds({0.0, 0.0, 0.3});
  ASSERT_FALSE(run.result.rows.empty());
  // The feet turn with the request: 16 landings (4 s) turn the last one by 0.3 rad/s x 4 s,
  // within the plan's alternating opening and closing steps (0.15 rad).
  std::vector<const Footstep*> landings;
  for (const Footstep& f : run.result.footsteps) {
    if (f.landing) landings.push_back(&f);
  }
  ASSERT_GT(landings.size(), 17u);
  const Footstep& last = *landings.back();
  const Footstep& before = *landings[landings.size() - 17];
  EXPECT_NEAR(static_cast<double>(last.begin_frame - before.begin_frame) * 0.01, 4.0, 1e-9);
  EXPECT_NEAR(
      std::remainder(last.support_world.yaw - before.support_world.yaw - 1.2, 2 * std::numbers::pi),
      0.0, 0.2);
  // In place: the CoM stays within 0.3 m of the start.
  EXPECT_LT(run.result.rows.back().com_true.norm(), 0.3);
}

TEST(MujocoMpc, SurvivesAOneNewtonSecondPushFromTheFront) {
  ex::MujocoWalkOptions o;
  o.speed = {0.1, 0.0, 0.0};
  o.duration = 6.0;
  o.pushes = {{3.0, {-10.0, 0.0, 0.0}, 0.1}};  // 1 N s
  const MpcWalk run = mpcWalk(o);
  const ex::MujocoWalkSummary& s = run.result.summary;
  ASSERT_FALSE(run.result.rows.empty());
  EXPECT_NEAR(s.applied_impulse_world.x(), -1.0, 0.05);
  EXPECT_FALSE(s.walk.fell) << s.walk.fall_time << " s: " << s.walk.fall_reason;
  EXPECT_EQ(run.statistics->failed, 0);
}

}  // namespace
}  // namespace rstep::test
