// An installed rstep embedded in a robot's program: the installed Nao description and default
// engine parameters, loaded with rstep::config, drive rstep::core's walking engine for a few
// frames. Exit 0 when every command is finite and the engine did not stop.
#include <cmath>
#include <cstdio>

#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/core/engine/walking_engine.hpp"

int main() {
  const std::filesystem::path data = RSTEP_DATA_DIR;
  auto description = rstep::config::loadRobotDescription(data / "robots/nao_v5.yaml");
  if (!description) return std::fprintf(stderr, "%s\n", description.error().message().c_str()), 2;
  auto parameters = rstep::config::loadEngineParameters(data / "engine/default.yaml");
  if (!parameters) return std::fprintf(stderr, "%s\n", parameters.error().message().c_str()), 2;

  auto created = rstep::WalkingEngine::create(*description, *parameters);
  if (!created) return std::fprintf(stderr, "%s\n", created.error().message().c_str()), 2;
  rstep::WalkingEngine& engine = *created;

  // 2 s of walking at 0.1 m/s; the sensors report the commanded joints and equal foot loads.
  rstep::SensorFrame sensors;
  sensors.joint_angles = engine.standingPose();
  const double fsr = rstep::totalMass(*description) * 9.80665 / 8.0;
  for (auto& foot : sensors.fsr_force) foot.fill(fsr);
  for (int k = 0; k < 200; ++k) {
    sensors.timestamp = k * 0.01;
    const rstep::JointCommand& command = engine.step({0.1, 0.0, 0.0, true}, sensors);
    for (double angle : command.angles)
      if (!std::isfinite(angle)) return std::fprintf(stderr, "frame %d: not finite\n", k), 1;
    sensors.joint_angles = command.angles;
  }
  const rstep::EngineSignals& s = engine.signals();
  std::printf("rstep consumer: preview %d frames, %lld frames walked, CoM target x %.4f m\n",
              engine.controller().gains().preview(), static_cast<long long>(s.frame),
              s.com_target.x());
  return s.fall == rstep::FallCause::kNone ? 0 : 1;
}
