// Loads the MuJoCo Nao's model and simulation options (rstep::mujoco::SimulationOptions) from
// YAML, on top of a robot profile's (`rstep walk --profile P --model FILE`), and writes them.
// docs/simulation.md documents every key.
//
// Layout: one map `mujoco`, its keys the ones of ModelOptions' and SimulationOptions' visit()
// (servo, kp, servo_time_constant, delay_frames, joint_noise, ...); the dotted key is the name
// errors print, e.g. "mujoco.kp", as in the docs' tables. Every key is optional: an absent key
// keeps the base's value (the profile's). An unknown key is refused. The result is checked by
// rstep::mujoco::validate, and a refusal names the key, its value and its line.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/mujoco/simulation.hpp"

namespace rstep::config {

/// `base` with the keys of the text's `mujoco` map applied, checked.
Expected<mujoco::SimulationOptions> parseMujocoOptions(std::string_view yaml,
                                                       const mujoco::SimulationOptions& base,
                                                       std::string_view source = "<string>");
/// The same from a file.
Expected<mujoco::SimulationOptions> loadMujocoOptions(const std::filesystem::path& path,
                                                      const mujoco::SimulationOptions& base);

/// Applies a file's keys to the options it is given (the file read once, here).
using MujocoOptionsOverride = std::function<std::optional<Error>(mujoco::SimulationOptions&)>;
Expected<MujocoOptionsOverride> mujocoOptionsOverride(const std::filesystem::path& path);

/// The options as such a file: every key with its value, unit and meaning in a comment; reads
/// back as the same options (the pushes, the pendulum's release, the beam and the seed are not
/// in it: the commands set them).
std::string mujocoOptionsYaml(const mujoco::SimulationOptions& options);

}  // namespace rstep::config
