// `rstep experiment push|pendulum|beam`: the paper's experiments C, D and E on the MuJoCo Nao as
// repeated, seeded trials (docs/experiments.md). Each experiment compares configurations of
// the engine (reactive stepping on and off; for the beam also the observer off); trial i uses
// configuration i mod n (alternating, as the paper did), and its random draw (the push time,
// the pendulum's release time, the beam's position) comes from a generator seeded by (seed, i),
// so the results do not depend on how many threads run the trials.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/experiments/configuration.hpp"
#include "rstep/experiments/mujoco_walk.hpp"

namespace rstep::experiments {

enum class TrialExperiment : std::uint8_t { kPush, kPendulum, kBeam };
/// "push", "pendulum", "beam".
const char* trialExperimentName(TrialExperiment experiment);
/// The experiment of a name, or nothing.
std::optional<TrialExperiment> parseTrialExperiment(const std::string& name);

/// How the beam lies across the path (experiment E).
enum class BeamLayout : std::uint8_t {
  kOneFoot,   ///< a short bar under the left foot only
  kBothFeet,  ///< a long bar across the path, under both feet
};
const char* beamLayoutName(BeamLayout layout);  ///< "one-foot", "both-feet"

/// One compared configuration of the engine (configuration.hpp).
using TrialConfiguration = EngineConfiguration;

/// The configurations an experiment compares by default: push and pendulum: reactive,
/// no_reactive; beam: reactive, no_reactive, no_observer (reactive stepping on, observer off).
std::vector<TrialConfiguration> trialConfigurations(TrialExperiment experiment);

/// docs/experiments.md has the table (defaults from the paper's section VI).
struct TrialExperimentOptions {
  TrialExperiment experiment = TrialExperiment::kPush;
  /// Per configuration, [1, 10000]; unset: the experiment's default (push 10, pendulum 30,
  /// beam 10).
  std::optional<int> trials;
  std::uint64_t seed = 1;
  int jobs = 1;  ///< threads, [1, 64]
  /// Simulated time of a trial [s], (0, 3600]; unset: the experiment's default (push: the
  /// latest push + 3.5 s; pendulum: the latest release + 4 s; beam: until the ankles are 0.2 m
  /// past the farthest beam, + 3 s).
  std::optional<double> duration;

  // Experiment C: walking at push_speed, a force pulse on the torso.
  double push_speed = 0.1;        ///< vx [m/s]
  double push_time = 6.5;         ///< earliest start of the pulse [s]
  double push_force = 20.0;       ///< [N], (0, 1000]
  double push_duration = 0.1;     ///< [s], (0, 10]: 20 N x 0.1 s = 2 N s
  double push_azimuth_deg = 180;  ///< direction of the force, atan2(Fy, Fx): 180 = from the front

  // Experiment D: walking in place, the pendulum.
  double pendulum_time = 4.0;       ///< earliest release [s]; the hit follows about 0.35 s later
  double pendulum_momentum = 1.13;  ///< [N s]
  double pendulum_azimuth_deg = 180;

  // Experiment E: walking at beam_speed towards the beam.
  double beam_speed = 0.05;  ///< vx [m/s]
  BeamLayout beam_layout = BeamLayout::kOneFoot;
  double beam_x = 0.25;  ///< nearest beam centre [m] (ankles start at x = 0)
  /// Length of the bar [m], (0, 10]; unset: 0.06 (one-foot: under the left sole only) or 1.0
  /// (both-feet).
  std::optional<double> beam_length;
  /// Centre y of the bar [m]; unset: the left ankle's line (walking.lateral_distance,
  /// one-foot) or 0 (both-feet).
  std::optional<double> beam_y;

  /// Every trial's start is drawn in [t, t + window) (push, pendulum) or the beam's x in
  /// [beam_x, beam_x + window * beam_speed) [s], [0, 10]; unset: one step cycle (2
  /// walking.step_duration).
  std::optional<double> window;

  /// The compared configurations (configuration.hpp: reactive, no_reactive, no_observer,
  /// capture_point, authors, velocity, mpc); empty: trialConfigurations(experiment). Fisher's
  /// test compares the first two.
  std::vector<TrialConfiguration> configurations;

  MujocoSensorNoise noise;
  mujoco::RobotProfile profile = mujoco::RobotProfile::kStiff;  ///< the simulated robot
  std::optional<double> torque_scale;                           ///< MujocoWalkOptions::torque_scale
  std::function<std::optional<Error>(mujoco::SimulationOptions&)> model_override;  ///< idem
  /// Where the engine parameters came from (e.g. the --config file), for results.md.
  std::string parameters_source = "the library defaults";
  /// Render the first trial of each configuration into <video_dir>/video_<configuration>.mp4
  /// (on the calling thread; needs an X display and ffmpeg).
  std::optional<std::filesystem::path> video_dir;
};

/// Checks every option, naming its command-line flag ("--trials", "--jobs", "--push-force",
/// ...), its value and the allowed range; also the first trial of every configuration's walk
/// options against the simulation's checks (the pendulum's largest momentum, ...).
std::optional<Error> validate(const TrialExperimentOptions& options,
                              const EngineParameters& parameters);

/// One trial.
struct TrialResult {
  int index = 0;
  int configuration = 0;          ///< into the configurations
  std::uint64_t seed = 0;         ///< of the trial's generator (and of the simulation's noise)
  double draw = 0;                ///< the trial's uniform number in [0, 1)
  double disturbance_time = 0;    ///< push start, pendulum release [s]; NaN for the beam
  double hit_time = 0;            ///< push start, pendulum's first contact [s]; NaN: none
  double impulse = 0;             ///< push: |applied impulse|; pendulum: impulse on the robot [N s]
  double momentum_at_hit = 0;     ///< pendulum: bob momentum at the hit [N s]; NaN otherwise
  double azimuth_deg = 0;         ///< direction of the push / the bob [deg]; NaN for the beam
  double beam_x = 0, beam_y = 0;  ///< [m]; NaN without the beam
  MujocoWalkSummary summary;
  /// The first trial of each configuration keeps its log (for the plots).
  std::optional<MujocoWalkResult> log;
  std::optional<std::filesystem::path> video;
};

/// Falls of one configuration.
struct ConfigurationOutcome {
  TrialConfiguration configuration;
  int trials = 0;
  int falls = 0;
  std::array<double, 2> fall_rate_ci95{};  ///< Wilson score interval
};

struct TrialExperimentResult {
  TrialExperimentOptions options;  ///< with the defaults resolved
  std::vector<TrialConfiguration> configurations;
  std::vector<TrialResult> trials;             ///< by index
  std::vector<ConfigurationOutcome> outcomes;  ///< by configuration
  double fisher_p = 1;  ///< two-sided, the first configuration against the second (1: one)
};

/// The options with their defaults filled in (trials, duration, window).
TrialExperimentOptions resolveDefaults(const TrialExperimentOptions& options,
                                       const EngineParameters& parameters);

/// The walk of trial `index` (its configuration, its draw): what runTrialExperiment runs.
MujocoWalkOptions trialWalkOptions(const TrialExperimentOptions& resolved, int index,
                                   double* draw = nullptr);

/// Called once per finished trial (from the thread that ran it, one call at a time).
using TrialProgress = std::function<void(const TrialResult& trial, int finished, int total)>;

/// Runs every trial on `jobs` threads (each its own engine and simulation).
Expected<TrialExperimentResult> runTrialExperiment(const RobotDescription& description,
                                                   const EngineParameters& parameters,
                                                   const TrialExperimentOptions& options,
                                                   const TrialProgress& progress = {});

/// trials.csv's text: one row a trial.
std::string trialsCsv(const TrialExperimentResult& result);
/// results.json's text: {"experiment", "configurations": [{"name", "trials", "falls",
/// "fall_rate_ci95"}], "fisher_p"}.
std::string resultsJson(const TrialExperimentResult& result);
/// results.md's text: the setup and the table of falls beside the paper's.
std::string resultsMarkdown(const TrialExperimentResult& result, bool plots_rendered);

/// trials.csv, results.json, results.md, fig9.png (measured and observed CoM x around the hit
/// of the first trial of each configuration) and trial_<configuration>/ (that trial's log,
/// summary and plots) in `dir` (created).
struct TrialOutputs {
  std::vector<std::filesystem::path> files;
  bool plots_rendered = false;
};
Expected<TrialOutputs> writeTrialOutputs(const TrialExperimentResult& result,
                                         const std::filesystem::path& dir,
                                         const std::optional<std::filesystem::path>& gnuplot);

}  // namespace rstep::experiments
