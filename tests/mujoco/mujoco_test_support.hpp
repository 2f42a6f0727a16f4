// Shared helpers of the MuJoCo tests: the standing pose and a simulation built from options
// (the Nao V5 description and kinematics come from the kinematics tests' support).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "../kinematics/kinematics_test_support.hpp"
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

}  // namespace rstep::test
