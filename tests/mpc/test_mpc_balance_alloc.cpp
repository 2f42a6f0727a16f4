// The walking engine's frame with the MPC as its balance controller allocates nothing: walking,
// turning, pushed and stopping on the LIPM robot, with either solver, its solves timed.
#include <gtest/gtest.h>

#include <memory>

#include "counting_new.hpp"
#include "kinematics_test_support.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/mpc/mpc_balance.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep::mpc {
namespace {

void expectNoAllocation(MpcSolver solver) {
  EngineParameters parameters;
  parameters.modifier.enabled = false;
  const auto statistics = std::make_shared<MpcSolveStatistics>();
  auto engine =
      WalkingEngine::create(test::naoV5(), parameters, makeMpcBalance(solver, statistics));
  ASSERT_TRUE(engine);
  sim::LipmPlantParameters plant = sim::plantFor(parameters, test::naoV5());
  plant.fall_criterion = sim::FallCriterion::kCapturePoint;
  const std::array<sim::Push, 1> pushes{sim::Push{sim::PushKind::kForce, 3.0, {6.0, 0.0}, 0.1}};
  auto robot = sim::LipmRobot::create(plant, test::naoV5().feet, pushes);
  ASSERT_TRUE(robot);
  robot->reset(*engine);
  std::int64_t external = 0;
  const long before = test::allocationCount();
  for (int k = 0; k < 900; ++k) {
    const WalkRequest request{0.1, 0.0, k > 500 ? 0.2 : 0.0, k < 750};
    engine->step(request, robot->sensors());
    robot->advance(*engine);
    if ((engine->signals().flags & kEngineExternalBalance) != 0) ++external;
  }
  engine->reset();
  const long after = test::allocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(external, 400);  // the MPC ran
  EXPECT_EQ(statistics->solves, external);
  EXPECT_FALSE(robot->plant().fell());
}

TEST(MpcBalanceAllocation, NoneInTheEngineFrameWithTheStructuredSolver) {
  expectNoAllocation(MpcSolver::kRiccati);
}

TEST(MpcBalanceAllocation, NoneInTheEngineFrameWithTheDenseSolver) {
  expectNoAllocation(MpcSolver::kDense);
}

}  // namespace
}  // namespace rstep::mpc
