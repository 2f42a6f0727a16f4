// The push-recovery envelope on the MuJoCo Nao (mujoco_envelope.hpp).
#include "rstep/experiments/mujoco_envelope.hpp"

#include <utility>

namespace rstep::experiments {

EnvelopePlant mujocoEnvelopePlant(const RobotDescription& description,
                                  const EngineParameters& parameters,
                                  const MujocoWalkOptions& base) {
  EnvelopePlant plant;
  plant.name = "mujoco";
  plant.control_period = description.control_period;
  plant.step_duration = parameters.walking.step_duration;
  plant.speed = base.speed;
  plant.walk = [description, parameters,
                base](const EnvelopeWalk& w) -> Expected<EnvelopeWalkOutcome> {
    MujocoWalkOptions options = base;
    options.duration = w.duration;
    options.seed = w.seed;
    options.log = false;
    options.after_fall = 0;
    options.video.reset();
    options.pushes.clear();
    if (w.pushed && w.impulse > 0) {
      mujoco::Push push;
      push.start = w.push_time;
      push.duration = w.push_duration;
      push.force_world << w.force(), 0.0;
      options.pushes.push_back(push);
    }
    options.balance = balanceFactory(w.configuration);
    auto walked = runMujocoWalk(description, configured(parameters, w.configuration), options);
    if (!walked) return walked.error();
    EnvelopeWalkOutcome outcome;
    outcome.fell = walked->summary.walk.fell;
    outcome.fall_time = walked->summary.walk.fall_time;
    if (w.footsteps) outcome.footsteps = std::move(walked->footsteps);
    return outcome;
  };
  return plant;
}

}  // namespace rstep::experiments
