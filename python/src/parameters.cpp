// Parameters between Python and the library: dicts read and written by visitors of the
// parameter declarations (rstep/core/common/parameter_declaration.hpp), so that every key,
// its checks and its messages are the parameter file's; YAML files through rstep_config.
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "parameter_dicts.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"

namespace rstep::python {
namespace {

std::filesystem::path data_directory;  // set once at import by the package

std::optional<std::filesystem::path> pathOf(const py::object& object) {
  if (py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__")) {
    return std::filesystem::path(
        py::module_::import("os").attr("fspath")(object).cast<std::string>());
  }
  return std::nullopt;
}

}  // namespace

std::filesystem::path shippedFile(const std::string& relative) {
  if (!data_directory.empty()) {
    const std::filesystem::path installed = data_directory / relative;
    std::error_code error;
    if (std::filesystem::exists(installed, error)) return installed;
  }
  return std::filesystem::path(RSTEP_SOURCE_DIR) / "data" / relative;
}

void setDataDirectory(const std::filesystem::path& directory) { data_directory = directory; }

RobotDescription robotFrom(const py::object& robot) {
  if (robot.is_none())
    return valueOr(config::loadRobotDescription(shippedFile("robots/nao_v5.yaml")));
  if (auto path = pathOf(robot)) return valueOr(config::loadRobotDescription(*path));
  throw py::type_error("robot: must be None (the shipped Nao) or the path of a description");
}

EngineParameters engineParametersFrom(const py::object& parameters,
                                      const std::filesystem::path& fallback) {
  if (parameters.is_none()) {
    if (fallback.empty()) return EngineParameters{};
    return valueOr(config::loadEngineParameters(fallback));
  }
  if (auto path = pathOf(parameters)) return valueOr(config::loadEngineParameters(*path));
  if (!py::isinstance<py::dict>(parameters)) {
    throw py::type_error(
        "parameters: must be None (the defaults), the path of a parameter file or a dict");
  }
  const auto p = readDeclared<EngineParameters>(parameters.cast<py::dict>(), "");
  raiseIf(validate(p));
  return p;
}

PreviewParameters previewParametersFrom(const py::dict& keywords) {
  const auto p = readDeclared<PreviewParameters>(keywords, "preview");
  raiseIf(validate(p));
  return p;
}

py::dict engineParametersDict(const EngineParameters& parameters) {
  return declaredDict(parameters);
}

py::object fromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

void bindParameters(py::module_& m) {
  m.def("_set_data_dir", [](const std::string& d) { setDataDirectory(d); });
  m.def(
      "data_file", [](const std::string& relative) { return shippedFile(relative).string(); },
      py::arg("relative"),
      "The path of a file shipped with rstep, e.g. data_file('engine/mujoco.yaml').");
  m.def(
      "default_parameters", [] { return engineParametersDict(EngineParameters{}); },
      "The library's default engine parameters as nested dicts (the parameter file's layout).");
  m.def(
      "load_parameters",
      [](const py::object& source) { return engineParametersDict(engineParametersFrom(source)); },
      py::arg("source"),
      "Engine parameters from a YAML file (or a dict), checked, as nested dicts with every key.");
  m.def(
      "parameters_yaml",
      [](const py::object& source) {
        return config::engineParametersYaml(engineParametersFrom(source));
      },
      py::arg("parameters"), "The parameters as a YAML parameter file (every key, commented).");
}

}  // namespace rstep::python
