// The subcommands of the rstep program (docs/commands.md): each lives in its own cmd_*.cpp and
// registers itself on the main CLI11 app; main.cpp runs the one that was chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "rstep/core/expected.hpp"
#include "rstep/core/preview_gains.hpp"
#include "rstep/experiments/lipm_example_output.hpp"

namespace rstep::app {

/// Exit codes of every command.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  ///< the inputs were fine but an output could not be written
  kExitUsage = 2,    ///< bad flags, values or input files: nothing was written
};

/// A registered subcommand and what to run when it was chosen.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command addGainsCommand(CLI::App& parent);
Command addLipmExampleCommand(CLI::App& parent);
Command addDemoCommand(CLI::App& parent);
Command addWalkCommand(CLI::App& parent);
/// `rstep experiment <name>` (now: timing, app/cmd_timing.cpp; built with rstep_mpc).
Command addExperimentCommand(CLI::App& parent);

/// Prints "rstep <command>: <message>" on one line to stderr and returns `code`.
int fail(const CLI::App& command, const std::string& message, int code);
inline int fail(const CLI::App& command, const Error& error, int code) {
  return fail(command, error.message(), code);
}

/// Every gain as JSON (the output of `rstep gains`): Gi, Gx, Gd, L, Ge, residual, then the
/// diagnostics and the parameters. Numbers in full precision.
std::string gainsJson(const PreviewGains& gains);

/// The LIPM example with the built-in reference (empty path) or the file's. Errors name the
/// file or the problem; nothing is written.
Expected<experiments::LipmExampleResult> runLipmExampleWith(const std::string& zmp_ref_path);

/// The files writeLipmExampleOutputs wrote, for a terminal: "lipm_example.csv, summary.json,
/// fig2.png, fig6.png".
std::string describeOutputs(const experiments::LipmOutputs& outputs);

/// The robot description shipped with rstep: ./data/robots/nao_v5.yaml, else the source tree's.
std::filesystem::path defaultRobotFile();

/// gnuplot on PATH, or nothing after printing the warning that plots are skipped.
std::optional<std::filesystem::path> findGnuplotOrWarn();

}  // namespace rstep::app
