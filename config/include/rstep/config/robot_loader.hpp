// Loads a robot description (rstep::RobotDescription) from a YAML file such as
// data/robots/nao_v5.yaml, and writes one. docs/robot.md documents every key.
//
// The file's layout is the description's declaration (the visit() functions of
// robot_description.hpp): the dotted key of a value is the name that errors print, e.g.
// "legs.joints.HipRoll.min". Every key is required but the declared optional numbers (the motor
// figures, required on the legs by validate()); an unknown key is refused, so that a typo cannot
// silently leave a value unset. After parsing, rstep::validate checks the values; its error
// gets the line of the offending key.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep::config {

/// Reads and checks a robot description. Errors (rstep::Error, message() is
/// "<name> = <value>: <what is allowed>"):
/// - the file cannot be read: name "file", the path and the system's reason;
/// - YAML syntax: name "file", the source with line and column, the parser's message;
/// - a missing key: its dotted name, "(missing)", what it must be and the line of its map;
/// - a wrong type (e.g. text where a number belongs, a list of the wrong length): its name,
///   the value with its line, what it must be;
/// - an unknown key: its name, its line, the keys allowed there;
/// - a value out of range: rstep::validate's error, with the line appended to the value.
Expected<RobotDescription> loadRobotDescription(const std::filesystem::path& path);

/// The same from YAML text; `source` names the text in messages (e.g. a file name).
Expected<RobotDescription> parseRobotDescription(std::string_view yaml,
                                                 std::string_view source = "<string>");

/// The description as YAML: every key with its value, unit and meaning in a comment; reads back
/// as the same description (parseRobotDescription).
std::string robotDescriptionYaml(const RobotDescription& description);

/// The field tables of docs/robot.md: every key of the file with unit, allowed values and
/// meaning, one table per map (one for all the joints of a chain, one for its links).
std::string robotDescriptionMarkdown();

}  // namespace rstep::config
