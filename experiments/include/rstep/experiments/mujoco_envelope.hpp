// The push-recovery envelope (envelope.hpp) on the simulated Nao in MuJoCo.
#pragma once

#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/experiments/envelope.hpp"
#include "rstep/experiments/mujoco_walk.hpp"

namespace rstep::experiments {

/// The MuJoCo Nao (runMujocoWalk without its log, stopped at the fall) with `base`'s walk
/// options (speed, sensor noise, torque scale; the pulse, duration, seed and configuration
/// come from the campaign). The pulse pushes the torso, as `rstep walk --push` does.
EnvelopePlant mujocoEnvelopePlant(const RobotDescription& description,
                                  const EngineParameters& parameters,
                                  const MujocoWalkOptions& base);

}  // namespace rstep::experiments
