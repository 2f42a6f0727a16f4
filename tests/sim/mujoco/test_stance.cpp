// The fixed standing pose (sim/mujoco/src/stance.cpp): an option out of range is refused by its
// name. The pose itself is checked standing in test_simulation.cpp
// (MujocoSimulation.StandingTenSecondsWithAFixedPoseDoesNotFall).
#include <gtest/gtest.h>

#include "kinematics_test_support.hpp"
#include "rstep/mujoco/stance.hpp"

namespace rstep::test {
namespace {

TEST(MujocoStance, AnOptionOutOfRangeIsRefusedByItsName) {
  mujoco::StanceOptions o;
  o.com_height = 0.4;
  const auto pose = mujoco::standingPose(naoV5Kinematics(), o);
  ASSERT_FALSE(pose);
  EXPECT_EQ(pose.error().message(),
            "stance.com_height = 0.4: must be finite and in [0.18, 0.3] (m)");
}

}  // namespace
}  // namespace rstep::test
