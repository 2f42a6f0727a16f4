// The configurations of the walking engine that the experiments compare (reactive stepping on
// and off, the observer off), by the names the command line and the outputs use.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"

namespace rstep::experiments {

/// Makes the engine's external balance controller for one walk (balance_controller.hpp);
/// empty: the engine's own preview controller.
using BalanceFactory = std::function<std::unique_ptr<BalanceController>()>;

/// One compared configuration of the engine.
struct EngineConfiguration {
  std::string name;      ///< "reactive", "no_reactive", "no_observer", "capture_point"
  bool reactive = true;  ///< reactive stepping on (if the parameters enable it)
  bool observer = true;  ///< the observer fed by the sensors (if the parameters enable it)
  /// The rule reactive stepping moves steps by (engine.step_adjustment).
  StepAdjustment adjustment = StepAdjustment::kAlgorithm1;
  /// Which measurement corrects the observer and which moves steps (engine.feedback).
  FeedbackStructure feedback = FeedbackStructure::kPaper;
  /// The MPC (Herdt et al., structured solver at 100 Hz) decides the CoM and the steps as the
  /// engine's balance controller, on the engine's sensors and observer (mpc::MpcBalance).
  bool mpc = false;
};

/// Whether this build has the MPC (RSTEP_BUILD_MPC): the configuration `mpc` needs it.
bool haveMpc() noexcept;

/// The balance controller of a configuration: the MPC's for `mpc`, empty for the others.
BalanceFactory balanceFactory(const EngineConfiguration& configuration);

/// Every configuration there is: reactive (the paper's engine), no_reactive (reactive stepping
/// off), no_observer (reactive stepping on, the observer open loop), capture_point (the
/// capture-point step adjustment instead of Algorithm 1), and with the MPC in the build mpc
/// (the MPC as the engine's balance controller, reactive stepping off).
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
