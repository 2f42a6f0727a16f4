// Shared by the translation units of the Python module rstep._rstep (docs/python.md): the
// conversions between Python objects and the libraries' types, and the parts' registrations.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep::python {

namespace py = pybind11;

/// The value, or a ValueError carrying the library's message (it names the parameter).
template <class T>
T valueOr(Expected<T> result) {
  if (!result) throw py::value_error(result.error().message());
  return std::move(result).value();
}
inline void raiseIf(const std::optional<Error>& error) {
  if (error) throw py::value_error(error->message());
}

/// A file shipped with rstep, e.g. "robots/nao_v5.yaml": in the installed share/rstep when the
/// package set it (setDataDirectory), else in the source tree the module was built from.
std::filesystem::path shippedFile(const std::string& relative);
void setDataDirectory(const std::filesystem::path& directory);

/// A robot description: None is the shipped Nao, a str or path-like its YAML file.
RobotDescription robotFrom(const py::object& robot);
/// Engine parameters: None is `fallback` (the library's defaults when it is empty), a str or
/// path-like a YAML file, a dict the keys of the file (nested by part; absent keys keep the
/// default, unknown keys are refused), checked by validate().
EngineParameters engineParametersFrom(const py::object& parameters,
                                      const std::filesystem::path& fallback = {});
/// The preview controller's parameters from keyword arguments (`rstep gains`' flags and every
/// other key of the file's preview part), checked; errors name "preview.<key>".
PreviewParameters previewParametersFrom(const py::dict& keywords);
/// The parameters as nested dicts, the layout of the parameter file.
py::dict engineParametersDict(const EngineParameters& parameters);

/// A fixed-size array as a 1-D NumPy array (a copy), e.g. the joint angles by JOINT_NAMES.
template <std::size_t N>
py::array_t<double> array(const std::array<double, N>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(N), values.data());
}

/// A force pulse (time [s], fx [N], fy [N]) or (time, fx, fy, duration [s]), world frame,
/// checked; errors name pushes[index].
sim::Push forcePulse(const std::vector<double>& push, double default_duration, int index);

/// JSON text the library wrote (summary.json, envelope.json, ...) as Python objects.
py::object fromJson(const std::string& text);

void bindParameters(py::module_& m);
void bindEngine(py::module_& m);
void bindPlants(py::module_& m);
void bindExperiments(py::module_& m);

}  // namespace rstep::python
