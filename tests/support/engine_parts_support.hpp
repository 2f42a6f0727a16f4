// Shared fixtures of the engine-part tests: the Nao V5's feet (docs/robot.md) built in code.
#pragma once

#include "rstep/core/robot/robot_description.hpp"

namespace rstep::test {

/// The Nao V5's left foot: outline and FSR positions in the sole frame.
inline FootDescription naoFeet() {
  FootDescription feet;
  feet.outline = {0.104, 0.054, 0.044, 0.044};
  feet.fsr[index(Fsr::kFrontLeft)] = {0.07025, 0.0299};
  feet.fsr[index(Fsr::kFrontRight)] = {0.07025, -0.0231};
  feet.fsr[index(Fsr::kRearLeft)] = {-0.03025, 0.0299};
  feet.fsr[index(Fsr::kRearRight)] = {-0.02965, -0.0191};
  return feet;
}

}  // namespace rstep::test
