// The walking engine (rstep::WalkingEngine) in the loop of the simulated Nao: its one API,
// sensors in, joint command out, at the control period.
#include <gtest/gtest.h>

#include <string>

#include "mujoco_test_support.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/core/walking_engine.hpp"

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

/// The engine's parameters for the simulated Nao (data/engine/mujoco.yaml).
EngineParameters mujocoParameters() {
  auto loaded =
      config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + "/data/engine/mujoco.yaml");
  if (!loaded) {
    ADD_FAILURE() << loaded.error().message();
    return {};
  }
  return *loaded;
}

// With the library defaults (the LIPM-tuned fast observer fed by the torso's tilt) the standing
// robot falls within a second (docs/engine.md, "On the simulated Nao"); the MuJoCo parameter
// set keeps the loop stable.
TEST(MujocoEngine, StandsTenSecondsWithTheEngineInTheLoop) {
  const StandRun run = standWithEngine(mujocoParameters(), 10.0);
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

TEST(MujocoEngine, WalksForwardTenSecondsWithTheObserverFedBySensors) {
  const EngineParameters parameters = mujocoParameters();
  auto engine = WalkingEngine::create(naoV5(), parameters);
  ASSERT_TRUE(engine.hasValue()) << engine.error().message();
  mujoco::SimulationOptions options;
  options.delay_frames = parameters.sensors.delay_frames;
  auto created = NaoSimulation::create(naoV5(), options);
  ASSERT_TRUE(created.hasValue()) << created.error().message();
  NaoSimulation sim = std::move(created).value();
  sim.reset(engine->standingPose());
  const Eigen::Vector3d com0 = sim.comWorld();
  const double period = naoV5().control_period;
  const int frames = static_cast<int>(std::lround(10.0 / period));
  int used = 0;
  for (int k = 0; k < frames && !sim.fallen(); ++k) {
    // Stands for 0.5 s, then walks (as `rstep walk` does).
    const WalkRequest request{0.1, 0.0, 0.0, k * period >= 0.5};
    sim.step(engine->step(request, sim.sensors()).angles);
    used += engine->signals().measurement_used ? 1 : 0;
  }
  EXPECT_FALSE(sim.fallen()) << "fell at " << sim.fallTime().value_or(0) << " s";
  EXPECT_GT(used, frames / 2);  // the observer was fed
  // Forward, if slower than requested (feet slip; docs/engine.md).
  EXPECT_GT(sim.comWorld().x() - com0.x(), 0.4);
}

}  // namespace
}  // namespace rstep::test
