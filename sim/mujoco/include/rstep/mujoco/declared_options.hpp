// Every declared options struct of the simulator (parameter_declaration.hpp), for the tables of
// docs/simulation.md (`rstep config --markdown` prints them, a test checks the docs hold them).
#pragma once

#include <string_view>

#include "rstep/mujoco/model.hpp"
#include "rstep/mujoco/simulation.hpp"
#include "rstep/mujoco/stance.hpp"
#include "rstep/mujoco/video.hpp"

namespace rstep::mujoco {

/// Calls table(options, prefix, meaning) for each struct's defaults, `prefix` being what its
/// refusals name it ("mujoco.beam.length = ..."), in the order of docs/simulation.md.
template <class Table>
void forEachDeclaredOptions(Table&& table) {
  table(ModelOptions{}, "mujoco", kModelOptionsMeaning);
  table(BeamOptions{}, "mujoco.beam", kBeamOptionsMeaning);
  table(PendulumOptions{}, "mujoco.pendulum", kPendulumOptionsMeaning);
  table(SimulationOptions{}, "mujoco", kSimulationOptionsMeaning);
  table(Push{}, "mujoco.pushes[i]",
        std::string_view("a force pulse (Push; addPush(): mujoco.push)"));
  table(PendulumRelease{}, "mujoco.pendulum_release", kPendulumReleaseMeaning);
  table(StanceOptions{}, "stance", std::string_view("the standing pose (StanceOptions)"));
  table(VideoOptions{}, "mujoco.video", std::string_view("the video (VideoOptions)"));
}

}  // namespace rstep::mujoco
