// The subcommands of the rstep program (docs/commands.md): each lives in its own cmd_*.cpp and
// registers itself on the main CLI11 app; main.cpp runs the one that was chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/control/preview_gains.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/experiments/lipm_example_output.hpp"
#include "rstep/sim/lipm_plant.hpp"
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/experiments/mujoco_walk.hpp"
#endif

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
/// `rstep config` (app/cmd_config.cpp): the engine parameters' defaults, a file checked or printed.
Command addConfigCommand(CLI::App& parent);
/// `rstep experiment <name>` (app/cmd_experiment.cpp): timing (app/cmd_timing.cpp, built with
/// rstep_mpc), push, pendulum and beam (app/cmd_experiment_trials.cpp, built with
/// rstep_mujoco_experiments).
Command addExperimentCommand(CLI::App& parent);
Command addExperimentTimingCommand(CLI::App& experiment);
std::vector<Command> addTrialExperimentCommands(CLI::App& experiment);
/// `rstep experiment envelope` (app/cmd_envelope.cpp): the push-recovery envelope.
Command addEnvelopeCommand(CLI::App& experiment);

#ifdef RSTEP_HAVE_MUJOCO
/// The MuJoCo model and sensor options of `rstep walk` and the experiments: --profile,
/// --torque-scale, --model and --joint-noise, --body-angle-noise, --gyro-noise,
/// --accelerometer-noise,
/// --fsr-noise (unset: the profile's).
/// gyro_flag = false: the caller registers --gyro-noise itself (it applies to the LIPM too).
void addMujocoModelOptions(CLI::App& app, std::string& profile,
                           experiments::MujocoSensorNoise& noise,
                           std::optional<double>& torque_scale, std::string& model_file,
                           bool gyro_flag = true);
/// --profile's value as a robot profile; the error names --profile.
Expected<mujoco::RobotProfile> profileFlag(const std::string& text);
/// --model FILE's keys as an override of the profile's options, checked on that profile now;
/// empty for no file. Errors name the file's key (docs/simulation.md).
Expected<std::function<std::optional<Error>(mujoco::SimulationOptions&)>> modelFlag(
    const std::string& file, mujoco::RobotProfile profile);
#endif

/// A staging directory beside `out` (".<name>.partial-<pid>"), created: a run writes there and
/// publishDirectory moves the files into `out` once complete. The error names --out.
Expected<std::filesystem::path> createStaging(const std::filesystem::path& out);

/// Comma-separated numbers, between min_count and max_count of them; the error names `what`.
Expected<std::vector<double>> parseNumbers(const std::string& text, const std::string& what,
                                           std::size_t min_count, std::size_t max_count);
/// --push T:FX,FY[:DUR]: a force (world frame) from T for DUR (default_duration when not given).
Expected<sim::Push> parsePush(const std::string& text, double default_duration);

/// Why a video cannot be rendered here (no X display: DISPLAY unset; no ffmpeg on PATH), as a
/// message naming `flag` = `value` and saying what to do (`xvfb-run -a <example>`); nothing
/// when it can.
std::optional<std::string> videoUnavailable(const std::string& flag, const std::string& value,
                                            const std::string& example);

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

/// A file shipped with rstep (e.g. "data/engine/lipm_noise.yaml"): relative to the current
/// directory, else the installed one (<prefix>/share/rstep/engine/lipm_noise.yaml beside
/// <prefix>/bin/rstep), else the source tree's.
std::filesystem::path shippedFile(const std::filesystem::path& relative);
/// The robot description shipped with rstep: ./data/robots/nao_v5.yaml, else the source tree's.
std::filesystem::path defaultRobotFile();
/// The engine parameter set of a robot profile of the MuJoCo Nao (by its name; any other name:
/// stiff's), relative to the shipped tree: "data/engine/" + experiments::profileParameterFile.
std::string mujocoEngineSet(std::string_view profile);
/// The default engine parameters of a MuJoCo run on `profile` (its set, found as shippedFile).
std::filesystem::path defaultMujocoEngineFile(std::string_view profile = "stiff");
/// The engine parameters of `config` (a YAML file); when it is empty those of `fallback`, when
/// that is empty too the library's defaults. Errors name the file.
Expected<EngineParameters> loadEngineParametersOr(const std::string& config,
                                                  const std::filesystem::path& fallback);

/// gnuplot on PATH, or nothing after printing the warning that plots are skipped.
std::optional<std::filesystem::path> findGnuplotOrWarn();

}  // namespace rstep::app
