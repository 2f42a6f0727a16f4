// The LIPM robot (sim/src/lipm_robot.cpp): the plant made for an engine.
#include <gtest/gtest.h>

#include "kinematics_test_support.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep {
namespace {

TEST(LipmRobot, ThePlantForAnEngineHasItsModelTheRobotsMassAndTheCompensatedDelay) {
  EngineParameters parameters;
  parameters.preview.zc = 0.25;
  parameters.sensors.delay_frames = 4;
  const sim::LipmPlantParameters plant = sim::plantFor(parameters, test::naoV5());
  EXPECT_EQ(plant.g, parameters.preview.g);
  EXPECT_EQ(plant.zc, 0.25);
  EXPECT_EQ(plant.dt, parameters.preview.dt);
  EXPECT_EQ(plant.mass, totalMass(test::naoV5()));
  EXPECT_EQ(plant.delay_frames, 4);
  EXPECT_EQ(plant.fall_criterion, sim::FallCriterion::kCapturePoint);
  EXPECT_TRUE(plant.com_noise_std.isZero());
}

}  // namespace
}  // namespace rstep
