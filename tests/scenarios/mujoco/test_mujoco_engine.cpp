// The walking engine (rstep::WalkingEngine) in the loop of the simulated Nao: its one API,
// sensors in, joint command out, at the control period.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "mujoco_test_support.hpp"
#include "rstep/core/engine/walking_engine.hpp"

namespace rstep::test {
namespace {

using mujoco::NaoSimulation;

struct StandRun {
  bool fallen = false;
  double fall_time = 0;
  double max_tilt = 0;
  double com_drift = 0;  ///< horizontal CoM distance from its start [m]
};

/// Stands (walk = false) for `seconds` with the engine in the loop; the simulation's sensor
/// delay equals the one the engine compensates.
StandRun standWithEngine(const EngineParameters& parameters, double seconds) {
  auto engine = WalkingEngine::create(naoV5(), parameters);
  if (!engine) {
    ADD_FAILURE() << engine.error().message();
    return {};
  }
  mujoco::SimulationOptions options;
  options.delay_frames = parameters.sensors.delay_frames;
  auto created = NaoSimulation::create(naoV5(), options);
  if (!created) {
    ADD_FAILURE() << created.error().message();
    return {};
  }
  NaoSimulation sim = std::move(created).value();
  sim.reset(engine->standingPose());
  const Eigen::Vector3d com0 = sim.comWorld();
  StandRun run;
  WalkRequest request;
  request.walk = false;
  const int frames = static_cast<int>(std::lround(seconds / naoV5().control_period));
  for (int k = 0; k < frames && !sim.fallen(); ++k) {
    sim.step(engine->step(request, sim.sensors()).angles);
    run.max_tilt = std::max(run.max_tilt, sim.torsoTilt());
  }
  run.fallen = sim.fallen();
  run.fall_time = sim.fallTime().value_or(0);
  run.com_drift = (sim.comWorld() - com0).head<2>().norm();
  return run;
}

TEST(MujocoEngine, StandsTenSecondsWithTheEngineInTheLoopWithoutObserverFeedback) {
  EngineParameters parameters;
  parameters.observer_feedback = false;  // the paper's "without observer" configuration
  const StandRun run = standWithEngine(parameters, 10.0);
  EXPECT_FALSE(run.fallen) << "fell at " << run.fall_time << " s";
  EXPECT_LT(run.max_tilt, 0.05);
  EXPECT_LT(run.com_drift, 0.01);
}

// With the library defaults (the LIPM-tuned fast observer fed by the torso's tilt) the standing
// robot falls within a second (docs/engine.md, "On the simulated Nao"); the MuJoCo parameter
// set keeps the loop stable.
TEST(MujocoEngine, StandsTenSecondsWithTheEngineInTheLoop) {
  const StandRun run = standWithEngine(mujocoEngineParameters(), 10.0);
  EXPECT_FALSE(run.fallen) << "fell at " << run.fall_time << " s";
  EXPECT_LT(run.max_tilt, 0.05);
  EXPECT_LT(run.com_drift, 0.01);
}

TEST(MujocoEngine, TheLipmTunedDefaultsFallOnThisPlant) {
  // Pins the finding that motivates data/engine/mujoco.yaml: if this starts to pass, the
  // defaults became robust enough and the docs should say so.
  const StandRun run = standWithEngine(EngineParameters{}, 3.0);
  EXPECT_TRUE(run.fallen);
}

/// Walks for `seconds` (standing for the first 0.5 s) at `speed` with the observer fed by the
/// sensors; the world displacement of the CoM and the torso's yaw at the end, or the fall time.
struct WalkRun {
  bool fallen = false;
  double fall_time = 0;
  Eigen::Vector2d moved = Eigen::Vector2d::Zero();
  double yaw = 0;
  int used = 0;  ///< frames in which the observer was fed
};

WalkRun walkWithEngine(const Eigen::Vector3d& speed, double seconds) {
  const EngineParameters parameters = mujocoEngineParameters();
  WalkRun run;
  auto engine = WalkingEngine::create(naoV5(), parameters);
  if (!engine) {
    ADD_FAILURE() << engine.error().message();
    return run;
  }
  mujoco::SimulationOptions options;
  options.delay_frames = parameters.sensors.delay_frames;
  auto created = NaoSimulation::create(naoV5(), options);
  if (!created) {
    ADD_FAILURE() << created.error().message();
    return run;
  }
  NaoSimulation sim = std::move(created).value();
  sim.reset(engine->standingPose());
  const Eigen::Vector3d com0 = sim.comWorld();
  const double period = naoV5().control_period;
  const int frames = static_cast<int>(std::lround(seconds / period));
  for (int k = 0; k < frames && !sim.fallen(); ++k) {
    const WalkRequest request{speed.x(), speed.y(), speed.z(), k * period >= 0.5};
    sim.step(engine->step(request, sim.sensors()).angles);
    run.used += engine->signals().measurement_used ? 1 : 0;
  }
  run.fallen = sim.fallen();
  run.fall_time = sim.fallTime().value_or(0);
  run.moved = (sim.comWorld() - com0).head<2>();
  const Eigen::Matrix3d r = sim.torsoWorld().linear();
  run.yaw = std::atan2(r(1, 0), r(0, 0));
  return run;
}

TEST(MujocoEngine, TurnsTenSecondsWithTheObserverFedBySensors) {
  // Fell at 6.8 s while the IMU's angles were taken about the world's axes.
  const WalkRun run = walkWithEngine({0.0, 0.0, 0.3}, 10.0);
  EXPECT_FALSE(run.fallen) << "fell at " << run.fall_time << " s";
  EXPECT_GT(run.used, 500);
  // 9.5 s at 0.3 rad/s is 2.85 rad of commanded turn; the soles slip in yaw (docs/engine.md:
  // the torso turned 2.21 rad here): at least two thirds of it, not more than commanded.
  const double turned = std::remainder(run.yaw, 2.0 * std::numbers::pi);
  EXPECT_GT(turned, 1.9);
  EXPECT_LT(turned, 2.85 + 0.2);
}

TEST(MujocoEngine, WalksForwardTenSecondsWithTheObserverFedBySensors) {
  const WalkRun run = walkWithEngine({0.1, 0.0, 0.0}, 10.0);
  EXPECT_FALSE(run.fallen) << "fell at " << run.fall_time << " s";
  EXPECT_GT(run.used, 500);  // the observer was fed
  // Forward, if slower than requested (feet slip; docs/engine.md).
  EXPECT_GT(run.moved.x(), 0.4);
}

}  // namespace
}  // namespace rstep::test
