// The engine configurations the experiments compare (configuration.hpp).
#include "rstep/experiments/configuration.hpp"

#include <algorithm>

#ifdef RSTEP_EXPERIMENTS_HAVE_MPC
#include "rstep/mpc/mpc_balance.hpp"
#endif

namespace rstep::experiments {

bool haveMpc() noexcept {
#ifdef RSTEP_EXPERIMENTS_HAVE_MPC
  return true;
#else
  return false;
#endif
}

std::vector<EngineConfiguration> knownConfigurations() {
  std::vector<EngineConfiguration> known{
      {"reactive", true, true},
      {"no_reactive", false, true},
      {"no_observer", true, false},
      {"capture_point", true, true, StepAdjustment::kCapturePoint},
      {"authors", true, true, StepAdjustment::kAlgorithm1, FeedbackStructure::kAuthors},
      {"velocity", true, true, StepAdjustment::kAlgorithm1, FeedbackStructure::kVelocity}};
  if (haveMpc()) {
    known.push_back(
        {"mpc", false, true, StepAdjustment::kAlgorithm1, FeedbackStructure::kPaper, true});
  }
  return known;
}

BalanceFactory balanceFactory(const EngineConfiguration& configuration) {
#ifdef RSTEP_EXPERIMENTS_HAVE_MPC
  if (configuration.mpc) return [] { return mpc::makeMpcBalance(mpc::MpcSolver::kRiccati); };
#else
  (void)configuration;
#endif
  return {};
}

EngineParameters configured(const EngineParameters& parameters,
                            const EngineConfiguration& configuration) {
  EngineParameters p = parameters;
  p.modifier.enabled = p.modifier.enabled && configuration.reactive;
  p.observer_feedback = p.observer_feedback && configuration.observer;
  if (configuration.adjustment != StepAdjustment::kAlgorithm1) {
    p.step_adjustment = configuration.adjustment;
  }
  if (configuration.feedback != FeedbackStructure::kPaper) p.feedback = configuration.feedback;
  return p;
}

Expected<std::vector<EngineConfiguration>> parseConfigurations(const std::string& list,
                                                               const std::string& flag) {
  const std::vector<EngineConfiguration> known = knownConfigurations();
  std::string names;
  for (const EngineConfiguration& c : known) names += (names.empty() ? "" : ", ") + c.name;
  std::vector<EngineConfiguration> chosen;
  std::vector<std::string> items;
  for (std::size_t at = 0; !list.empty() && at <= list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    items.push_back(list.substr(at, comma - at));
    at = comma + 1;
  }
  for (const std::string& item : items) {
    const auto found = std::find_if(known.begin(), known.end(),
                                    [&](const EngineConfiguration& c) { return c.name == item; });
    if (found == known.end() && item == "mpc") {
      return Error{flag, "'" + list + "'",
                   "'mpc' needs the MPC, which this build does not have (RSTEP_BUILD_MPC=OFF)"};
    }
    if (found == known.end()) {
      return Error{flag, "'" + list + "'",
                   "'" + item + "' is not a configuration: each name must be one of " + names};
    }
    if (std::any_of(chosen.begin(), chosen.end(),
                    [&](const EngineConfiguration& c) { return c.name == item; })) {
      return Error{flag, "'" + list + "'", "names '" + item + "' twice: each name at most once"};
    }
    chosen.push_back(*found);
  }
  if (chosen.empty()) {
    return Error{flag, "'" + list + "'", "must name at least one configuration of " + names};
  }
  return chosen;
}

}  // namespace rstep::experiments
