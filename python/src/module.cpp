// The extension rstep._rstep: the parts registered in one module (the package rstep re-exports
// it, docs/python.md).
#include "bindings.hpp"

PYBIND11_MODULE(_rstep, m) {
  m.doc() = "rstep: the walking engine with reactive stepping, its plants and experiments";
  rstep::python::bindParameters(m);
  rstep::python::bindEngine(m);
  rstep::python::bindPlants(m);
  rstep::python::bindExperiments(m);
}
