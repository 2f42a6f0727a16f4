// The configurations of the walking engine that the experiments compare (reactive stepping on
// and off, the observer off), by the names the command line and the outputs use.
#pragma once

#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"

namespace rstep::experiments {

/// One compared configuration of the engine.
struct EngineConfiguration {
  std::string name;      ///< "reactive", "no_reactive", "no_observer", "capture_point"
  bool reactive = true;  ///< reactive stepping on (if the parameters enable it)
  bool observer = true;  ///< the observer fed by the sensors (if the parameters enable it)
  /// The rule reactive stepping moves steps by (engine.step_adjustment).
  StepAdjustment adjustment = StepAdjustment::kAlgorithm1;
  /// Which measurement corrects the observer and which moves steps (engine.feedback).
  FeedbackStructure feedback = FeedbackStructure::kPaper;
};

/// Every configuration there is: reactive (the paper's engine), no_reactive (reactive stepping
/// off), no_observer (reactive stepping on, the observer open loop), capture_point (the
/// capture-point step adjustment instead of Algorithm 1).
std::vector<EngineConfiguration> knownConfigurations();

/// The engine parameters of a configuration: reactive stepping and the observer switched off
/// when it says so (never on when the parameters have them off); its step adjustment and
/// feedback structure where it names others than the paper's (otherwise the parameters').
EngineParameters configured(const EngineParameters& parameters,
                            const EngineConfiguration& configuration);

/// The configurations of a comma-separated list of names ("reactive,no_reactive"), in its
/// order. Refuses an empty list, unknown names and repeated names, naming `flag`.
Expected<std::vector<EngineConfiguration>> parseConfigurations(const std::string& list,
                                                               const std::string& flag);

}  // namespace rstep::experiments
