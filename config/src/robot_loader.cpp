#include "rstep/config/robot_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

#include "parameter_visitors.hpp"
#include "rstep/config/parameter_text.hpp"
#include "yaml_reader.hpp"

namespace rstep::config {
namespace {

using detail::Failure;
using detail::MapReader;
using detail::nodeOf;
using detail::Source;

RobotDescription readDescription(MapReader root) {
  RobotDescription d;
  detail::YamlReadVisitor reader(root, detail::Keys::kRequired);
  visit(d, reader);
  root.finish();
  return d;
}

}  // namespace

Expected<RobotDescription> parseRobotDescription(std::string_view yaml, std::string_view source) {
  const Source src(source);
  YAML::Node root;
  if (auto e = detail::loadYaml(yaml, source, root)) return *e;
  try {
    RobotDescription description = readDescription(MapReader(src, root, ""));
    if (auto e = validate(description)) {
      e->value += " (" + src.where(nodeOf(root, e->parameter)) + ")";
      return *e;
    }
    return description;
  } catch (const Failure& failure) {
    return failure.error;
  } catch (const YAML::Exception& e) {
    return Error{"file", std::string(source),
                 "could not be read as a robot description (" + e.msg + ")"};
  }
}

Expected<RobotDescription> loadRobotDescription(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  return parseRobotDescription(*text, path.string());
}

std::string robotDescriptionYaml(const RobotDescription& description) {
  return "# A robot description as `rstep config --print-robot FILE` writes it. Units SI; every\n"
         "# figure for the left side (the right side is its mirror image). Every key is required\n"
         "# but the motor figures of the arm and head joints; docs/robot.md gives each one's\n"
         "# allowed values.\n" +
         declaredYaml(description);
}

std::string robotDescriptionMarkdown() {
  RobotDescription d;
  MarkdownVisitor tables(MarkdownVisitor::Defaults::kNone, "Top level");
  visit(d, tables);
  return tables.text();
}

}  // namespace rstep::config
