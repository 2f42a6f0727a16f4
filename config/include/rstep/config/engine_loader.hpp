// Loads the walking engine's parameters (rstep::EngineParameters) from YAML, e.g.
// data/engine/default.yaml. docs/engine.md and docs/parameters.md document every key.
//
// Layout: one map per part (preview, step_modifier, walking, swing, orientation, sensors, arms,
// fall, engine), keys as each struct's visit() declares them; the dotted key is the name errors
// print, e.g. "walking.step_duration". `rstep config --defaults` prints every key.
// Every key is optional: an absent key keeps the library default. An unknown key is refused
// (a typo must not silently keep a default). The values are then checked by
// rstep::validate(EngineParameters), and a refusal names the key, its value and its line.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"

namespace rstep::config {

Expected<EngineParameters> loadEngineParameters(const std::filesystem::path& path);
Expected<EngineParameters> parseEngineParameters(std::string_view yaml,
                                                 std::string_view source = "<string>");

/// The parameters as YAML: every key with its value, unit and meaning in a comment; reads back
/// as the same parameters. Of EngineParameters{}: data/engine/default.yaml.
std::string engineParametersYaml(const EngineParameters& parameters);

/// The tables of docs/parameters.md: every key of the file with unit, library default, allowed
/// values and meaning, one table per part.
std::string engineParametersMarkdown();

}  // namespace rstep::config
