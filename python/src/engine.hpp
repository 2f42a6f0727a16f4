// The walking engine as the Python module holds it: with its robot description, which the
// plants built on it need (feet, mass).
#pragma once

#include "bindings.hpp"

namespace rstep::python {

struct Engine {
  RobotDescription description;
  WalkingEngine engine;
};

Engine makeEngine(const py::object& robot, const py::object& parameters);
py::dict signalsDict(const EngineSignals& signals);

}  // namespace rstep::python
