// rstep experiment <name>: the parent of the paper's experiments, one sub-command each: timing
// (section VI-B, app/cmd_timing.cpp, with the MPC baseline) and push, pendulum, beam (sections
// VI-C to VI-E on the MuJoCo Nao, app/cmd_experiment_trials.cpp). docs/commands.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "commands.hpp"

namespace rstep::app {

Expected<std::filesystem::path> createStaging(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path staging =
      parent / ("." + out.filename().string() + ".partial-" + std::to_string(getpid()));
  std::error_code ec;
  fs::create_directories(staging, ec);
  if (ec) {
    return Error{"--out", out.string(),
                 "could not create " + staging.string() + ": " + ec.message()};
  }
  return staging;
}

Command addExperimentCommand(CLI::App& parent) {
  std::vector<std::string> names{"envelope"};
#ifdef RSTEP_HAVE_MPC
  names.push_back("timing");
#endif
#ifdef RSTEP_HAVE_MUJOCO
  names.insert(names.end(), {"push", "pendulum", "beam"});
#endif
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  CLI::App* app = parent.add_subcommand(
      "experiment", "The paper's experiments, one sub-command each (" + list + ").");
  // An unknown name is refused by run() below with the list of names (not by CLI11, whose
  // message would not say what is allowed).
  app->require_subcommand(0, 1);
  std::vector<Command> experiments;  // registered before allow_extras(), which they would inherit
  experiments.push_back(addEnvelopeCommand(*app));
#ifdef RSTEP_HAVE_MPC
  experiments.push_back(addExperimentTimingCommand(*app));
#endif
#ifdef RSTEP_HAVE_MUJOCO
  for (Command& c : addTrialExperimentCommands(*app)) experiments.push_back(std::move(c));
#endif
  app->allow_extras();
  return {app, [app, experiments, list] {
            // With allow_extras, what a sub-command did not recognise ends up here.
            const std::vector<std::string> extras = app->remaining();
            for (const Command& c : experiments) {
              if (!c.app->parsed()) continue;
              if (!extras.empty()) {
                return fail(*c.app,
                            "The following argument was not expected: " + extras.front() +
                                " (see rstep experiment " + c.app->get_name() + " --help)",
                            kExitUsage);
              }
              return c.run();
            }
            if (extras.empty() || extras.front().rfind('-', 0) == 0) {
              return fail(*app, "an experiment is required: one of " + list, kExitUsage);
            }
            return fail(*app, "experiment = '" + extras.front() + "': must be one of " + list,
                        kExitUsage);
          }};
}

}  // namespace rstep::app
