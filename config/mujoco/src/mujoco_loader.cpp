#include "rstep/config/mujoco_loader.hpp"

#include <memory>
#include <utility>

#include "parameter_visitors.hpp"
#include "rstep/config/parameter_text.hpp"
#include "yaml_reader.hpp"

namespace rstep::config {
namespace {

using detail::Failure;
using detail::MapReader;
using detail::Source;

/// The file's one map: the model's keys and the simulation's, side by side, as the docs list
/// them under "mujoco".
struct MujocoFile {
  mujoco::SimulationOptions options;
};

template <class V>
void visit(MujocoFile& file, V& v) {
  v.section("mujoco", mujoco::kSimulationOptionsMeaning, [&] {
    visit(file.options.model, v);
    visit(file.options, v);
  });
}

}  // namespace

Expected<mujoco::SimulationOptions> parseMujocoOptions(std::string_view yaml,
                                                       const mujoco::SimulationOptions& base,
                                                       std::string_view source) {
  const Source src(source);
  YAML::Node root;
  if (auto e = detail::loadYaml(yaml, source, root)) return *e;
  try {
    MujocoFile file{base};
    if (!root.IsNull()) {  // an empty file: the base as it is
      MapReader top(src, root, "");
      detail::YamlReadVisitor reader(top);
      visit(file, reader);
      top.finish();
    }
    if (auto e = mujoco::validate(file.options)) {
      const YAML::Node node = detail::nodeOf(root, e->parameter);
      if (node != root) e->value += " (" + src.where(node) + ")";
      return *e;
    }
    return file.options;
  } catch (const Failure& failure) {
    return failure.error;
  } catch (const YAML::Exception& e) {
    return Error{"file", std::string(source),
                 "could not be read as MuJoCo options (" + e.msg + ")"};
  }
}

Expected<mujoco::SimulationOptions> loadMujocoOptions(const std::filesystem::path& path,
                                                      const mujoco::SimulationOptions& base) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  return parseMujocoOptions(*text, base, path.string());
}

Expected<MujocoOptionsOverride> mujocoOptionsOverride(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  auto shared = std::make_shared<const std::string>(std::move(text).value());
  const std::string source = path.string();
  return MujocoOptionsOverride(
      [shared, source](mujoco::SimulationOptions& options) -> std::optional<Error> {
        auto applied = parseMujocoOptions(*shared, options, source);
        if (!applied) return applied.error();
        options = std::move(applied).value();
        return std::nullopt;
      });
}

std::string mujocoOptionsYaml(const mujoco::SimulationOptions& options) {
  MujocoFile file;  // the beam and the pendulum are not written: the commands set them
  file.options = options;
  file.options.model.beam.reset();
  file.options.model.pendulum.reset();
  return "# The MuJoCo Nao's options as `rstep config --print-model PROFILE` writes them\n"
         "# (`--model FILE` of rstep walk and the experiments reads them on top of the\n"
         "# profile's). Units SI. Every key is optional; an unknown key is refused.\n"
         "# docs/simulation.md gives each one's allowed values.\n" +
         declaredYaml(file);
}

}  // namespace rstep::config
