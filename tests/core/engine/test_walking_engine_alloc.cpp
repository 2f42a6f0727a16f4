// WalkingEngine::step() allocates nothing: walking, turning, stopping, pushed (modifications,
// swing replans), with bad sensors and once the fall guard has tripped, on the LIPM robot (whose
// per-frame path allocates nothing either).
#include <gtest/gtest.h>

#include <limits>

#include "counting_new.hpp"
#include "kinematics_test_support.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep {
namespace {

/// Walks, turns, stops, is pushed and gets bad sensors; counts the allocations of step().
void expectNoAllocation(EngineParameters parameters, bool stage_timing = false) {
  parameters.sensors.delay_frames = 0;
  auto engine = WalkingEngine::create(test::naoV5(), parameters);
  ASSERT_TRUE(engine);
  engine->setStageTiming(stage_timing);
  sim::LipmPlantParameters plant;
  plant.mass = totalMass(test::naoV5());
  plant.com_noise_std.setConstant(0.001);
  plant.fall_criterion = sim::FallCriterion::kCapturePoint;
  const std::array<sim::Push, 2> pushes{sim::Push{sim::PushKind::kForce, 3.0, {6.0, 0.0}, 0.1},
                                        sim::Push{sim::PushKind::kForce, 6.0, {0.0, 4.0}, 0.1}};
  auto robot = sim::LipmRobot::create(plant, test::naoV5().feet, pushes);
  ASSERT_TRUE(robot);
  robot->reset(*engine);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  const long before = test::allocationCount();
  std::int64_t modified = 0;
  for (int k = 0; k < 1200; ++k) {
    WalkRequest request{0.1, 0.02, k > 600 ? 0.3 : 0.0, k < 1000};
    SensorFrame sensors = robot->sensors();
    if (k % 97 == 0) sensors.body_angle.x() = nan;
    if (k % 89 == 0) sensors.fsr_force[1].fill(nan);
    engine->step(request, sensors);
    robot->advance(*engine);
    modified += engine->signals().modification_count;
  }
  // The fall guard trips (a tilt of 1 rad) and holds: its path allocates nothing either.
  for (int k = 0; k < 20; ++k) {
    SensorFrame sensors = robot->sensors();
    sensors.body_angle = {0.0, 1.0};
    engine->step(WalkRequest{0.1, 0.0, 0.0, true}, sensors);
  }
  const bool tripped = (engine->signals().flags & kEngineFallen) != 0;
  engine->reset();
  const long after = test::allocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(modified, 0);  // the pushes made Algorithm 1 act
  EXPECT_TRUE(tripped);
}

TEST(WalkingEngineAllocation, StepAllocatesNothing) { expectNoAllocation(EngineParameters{}); }

TEST(WalkingEngineAllocation, StepAllocatesNothingWithStageTiming) {
  expectNoAllocation(EngineParameters{}, true);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheCapturePointBaseline) {
  EngineParameters parameters;
  parameters.step_adjustment = StepAdjustment::kCapturePoint;
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheAuthorsFeedback) {
  EngineParameters parameters;
  parameters.feedback = FeedbackStructure::kAuthors;
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheAuthorsFeedbackAndTheGyrosVelocity) {
  EngineParameters parameters;
  parameters.feedback = FeedbackStructure::kAuthors;
  parameters.authors_velocity = true;
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheVelocityFeedback) {
  EngineParameters parameters;
  parameters.feedback = FeedbackStructure::kVelocity;
  parameters.sensors.velocity_filter_time = 0.05;
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheStepObserver) {
  EngineParameters parameters;
  parameters.preview.ql = Eigen::Matrix3d::Identity();
  parameters.step_observer_ql = {1.0, 100.0, 1.0};
  expectNoAllocation(parameters);
  parameters.feedback = FeedbackStructure::kVelocity;  // with the velocity channel's gain
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheCoMFromTheLegs) {
  // data/engine/mujoco_real_nao_legs.yaml's structure: the legs' CoM and its rate as the
  // velocity output.
  EngineParameters parameters;
  parameters.sensors.com_source = ComSource::kKinematics;
  parameters.feedback = FeedbackStructure::kVelocity;
  parameters.sensors.velocity_filter_time = 0.03;
  expectNoAllocation(parameters);
}

TEST(WalkingEngineAllocation, StepAllocatesNothingWithTheSimulatedNaosParameters) {
  // data/engine/mujoco.yaml: the sole's tilt, residual filters, Algorithm 1's dead band.
  auto loaded = config::loadEngineParameters(RSTEP_SOURCE_DIR "/data/engine/mujoco.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  loaded->modifier.dead_band = 0.002;  // small enough for the LIPM robot's pushes to act
  expectNoAllocation(*loaded);
}

}  // namespace
}  // namespace rstep
