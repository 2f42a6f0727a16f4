// Shared helpers of the MuJoCo tests: the standing pose, a simulation built from options and the
// engine's MuJoCo parameter set (the Nao V5 description and kinematics come from the kinematics
// tests' support).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "kinematics_test_support.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/mujoco/simulation.hpp"
#include "rstep/mujoco/stance.hpp"

namespace rstep::test {

/// The bent-knee standing pose (CoM 0.26 m above the soles).
inline const JointAngles& standingPose() {
  static const JointAngles pose = [] {
    auto q = mujoco::standingPose(naoV5Kinematics());
    if (!q) {
      ADD_FAILURE() << q.error().message();
      std::abort();
    }
    return *q;
  }();
  return pose;
}

/// A simulation reset to the standing pose (fails the test on an error).
inline mujoco::NaoSimulation standingSimulation(const mujoco::SimulationOptions& options = {}) {
  auto sim = mujoco::NaoSimulation::create(naoV5(), options);
  if (!sim) {
    ADD_FAILURE() << sim.error().message();
    std::abort();
  }
  sim->reset(standingPose());
  return std::move(*sim);
}

/// The engine's parameters for the simulated Nao (data/engine/mujoco.yaml; the test target
/// defines RSTEP_SOURCE_DIR).
inline EngineParameters mujocoEngineParameters() {
  auto loaded =
      config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + "/data/engine/mujoco.yaml");
  if (!loaded) {
    ADD_FAILURE() << loaded.error().message();
    return {};
  }
  return *loaded;
}

}  // namespace rstep::test
