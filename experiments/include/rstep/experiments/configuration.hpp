// The configurations of the walking engine that the experiments compare (reactive stepping on
// and off, the observer off), by the names the command line and the outputs use.
#pragma once

#include <string>
#include <vector>

#include "rstep/core/expected.hpp"

namespace rstep::experiments {

/// One compared configuration of the engine.
struct EngineConfiguration {
  std::string name;      ///< "reactive", "no_reactive", "no_observer"
  bool reactive = true;  ///< Algorithm 1 on (if the parameters enable it)
  bool observer = true;  ///< the observer fed by the sensors (if the parameters enable it)
};

/// Every configuration there is: reactive (the paper's engine), no_reactive (Algorithm 1 off),
/// no_observer (reactive stepping on, the observer open loop).
std::vector<EngineConfiguration> knownConfigurations();

/// The configurations of a comma-separated list of names ("reactive,no_reactive"), in its
/// order. Refuses an empty list, unknown names and repeated names, naming `flag`.
Expected<std::vector<EngineConfiguration>> parseConfigurations(const std::string& list,
                                                               const std::string& flag);

}  // namespace rstep::experiments
