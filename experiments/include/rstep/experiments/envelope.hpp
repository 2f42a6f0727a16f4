// `rstep experiment envelope`: the push-recovery envelope of a walking robot (docs/
// experiments.md, "Envelope"). For every compared configuration of the engine, every force
// direction and every moment of one stride, the threshold impulse: the largest impulse of a
// force pulse that the robot survives, found by bisection. The plant is given as an
// EnvelopePlant (the LIPM robot here, the MuJoCo Nao in mujoco_envelope.hpp), so the same
// campaign runs on both.
//
// Every walk is a pure function of its inputs (configuration, pulse, seed), cells are
// independent and their results are stored by index: the outputs do not depend on how many
// threads (--jobs) or MPI ranks (ProcessGroup) ran them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/experiments/configuration.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/walk.hpp"

namespace rstep::experiments {

// ---------------------------------------------------------------------------------------------
// The threshold search

/// The result of a threshold search on the impulse grid {i * step, i = 0..n}, step = max / n,
/// n = ceil(impulse_max / resolution).
struct ThresholdSearch {
  double threshold = 0;   ///< the largest impulse found survived [N s] (0: none above 0)
  double step = 0;        ///< the grid step [N s], <= the resolution
  bool censored = false;  ///< impulse_max itself was survived: the threshold is >= impulse_max
  int walks = 0;          ///< survival tests run
};

/// Bisection for the largest impulse that `survives` on the grid: tests impulse_max first
/// (survived: censored), then halves the bracket [survived, fell] (impulse 0 taken as survived)
/// until it spans one grid step. For a monotone predicate the threshold is exact on the grid:
/// survives(threshold) and !survives(threshold + step). Errors of the predicate are returned.
/// Preconditions (validate(EnvelopeOptions)): 0 < resolution <= impulse_max.
Expected<ThresholdSearch> findThreshold(double impulse_max, double resolution,
                                        const std::function<Expected<bool>(double)>& survives);

/// The grid's size n = ceil(impulse_max / resolution) (a tolerance of 1e-9 absorbs rounding).
int impulseGridSize(double impulse_max, double resolution);

// ---------------------------------------------------------------------------------------------
// The plant

/// One walk of the campaign: a configuration, at most one force pulse, a duration.
struct EnvelopeWalk {
  EngineConfiguration configuration;
  bool pushed = false;     ///< false: the undisturbed walk
  double push_time = 0;    ///< start of the pulse [s]
  double azimuth_deg = 0;  ///< direction of the force, atan2(Fy, Fx) (0: pushed forwards)
  double impulse = 0;      ///< |F| * duration [N s]
  double push_duration = 0.1;
  double duration = 0;     ///< simulated time [s]
  std::uint64_t seed = 1;  ///< the plant's noise
  bool footsteps = false;  ///< return the landings (for the gait phase)

  /// The pulse's force, world frame (x, y) [N]: impulse / push_duration towards azimuth_deg.
  [[nodiscard]] Eigen::Vector2d force() const;
};

struct EnvelopeWalkOutcome {
  bool fell = false;
  double fall_time = -1;            ///< [s]
  std::vector<Footstep> footsteps;  ///< every landing (when asked)
};

/// A plant the campaign walks on. walk() is called from several threads at once.
struct EnvelopePlant {
  std::string name;           ///< "lipm", "mujoco" (envelope.json's "plant")
  double control_period = 0;  ///< [s]
  double step_duration = 0;   ///< walking.step_duration [s]: a stride is two steps
  Eigen::Vector3d speed = Eigen::Vector3d::Zero();  ///< the walk request (vx, vy, vtheta)
  std::function<Expected<EnvelopeWalkOutcome>(const EnvelopeWalk&)> walk;
};

/// The LIPM robot (runLipmWalk without its log, stopped at the fall), with `base`'s walk
/// options (speed, noise, delay; pushes, duration, seed and the configuration come from the
/// campaign).
EnvelopePlant lipmEnvelopePlant(const RobotDescription& description,
                                const EngineParameters& parameters, const WalkOptions& base);

// ---------------------------------------------------------------------------------------------
// The campaign

/// docs/experiments.md ("Envelope") has the table; the flags are named in the comments.
struct EnvelopeOptions {
  std::vector<EngineConfiguration> configurations;  ///< --configurations; empty: the default
  int directions = 8;          ///< --directions, [1, 360], evenly from azimuth 0
  int phases = 10;             ///< --phases, [1, 1000], evenly over one stride
  double time = 4.0;           ///< --time: the first push start [s], [0, 3600]
  double push_duration = 0.1;  ///< --push-duration [s], (0, 10]
  double impulse_max = 6.0;    ///< --impulse-max [N s], (0, 100]
  double resolution = 0.05;    ///< --resolution [N s], (0, impulse_max]
  double settle = 3.0;         ///< --settle: walked after the pulse ends [s], (0, 600]
  std::uint64_t seed = 1;      ///< --seed: of every cell's noise
  /// --seeds: noise realisations per cell, [1, 100]; a cell's threshold is the median of its
  /// searches (on a plant without noise every realisation walks alike).
  int seeds = 1;
  int jobs = 1;  ///< --jobs: threads per process, [1, 64]
  /// --scan: cells per configuration re-checked by a dense scan of the whole impulse grid (to
  /// measure how often survival is not monotone in the impulse), [0, cells].
  int scan_cells = 0;
  std::string parameters_source = "the library defaults";  ///< for envelope.md
};

/// "reactive,no_reactive": the configurations compared by default.
std::vector<EngineConfiguration> defaultEnvelopeConfigurations();

/// Checks every option, naming its flag, its value and the allowed range.
std::optional<Error> validate(const EnvelopeOptions& options);

/// One search: a configuration, a direction, a phase, a noise realisation.
struct EnvelopeCell {
  int configuration = 0;  ///< into the configurations
  int direction = 0;
  int phase = 0;
  int realisation = 0;  ///< of the cell's noise, [0, seeds)
  double azimuth_deg = 0;
  double push_time = 0;         ///< [s]
  Side support = Side::kLeft;   ///< the support foot at the push (undisturbed walk)
  bool single_support = false;  ///< single (true) or double support at the push
  double step_fraction = 0;     ///< how far into the step (touch-down to touch-down), [0, 1)
  ThresholdSearch search;
  std::uint64_t seed = 0;
};

/// A dense scan of one cell: survival at every impulse of the grid.
struct EnvelopeScan {
  int cell = 0;  ///< into the cells
  std::vector<double> impulses;
  std::vector<bool> fell;
  [[nodiscard]] bool monotone() const;     ///< no survived impulse above a fallen one
  [[nodiscard]] double firstFall() const;  ///< the lowest fallen impulse; NaN: none
};

struct EnvelopeResult {
  std::string plant;
  Eigen::Vector3d speed = Eigen::Vector3d::Zero();  ///< the plant's walk request
  EnvelopeOptions options;                          ///< with the configurations resolved
  double stride = 0;                                ///< two steps [s]
  double walk_duration = 0;
  std::vector<EnvelopeCell> cells;  ///< by (configuration, direction, phase, realisation)
  std::vector<EnvelopeScan> scans;
  std::vector<bool> baseline_fell;  ///< per configuration: the undisturbed walk fell
  long long walks = 0;              ///< every walk run, baselines and scans included

  [[nodiscard]] const EnvelopeCell& cell(int configuration, int direction, int phase,
                                         int realisation = 0) const;
  /// The cell's threshold: the median over its noise realisations [N s].
  [[nodiscard]] double threshold(int configuration, int direction, int phase) const;
};

/// After every finished item (undisturbed walk, cell or scan) of this process.
struct EnvelopeProgressState {
  int done = 0;               ///< items finished on this process
  int total = 0;              ///< items of this process
  long long walks = 0;        ///< walks run so far on this process
  long long walks_bound = 0;  ///< at most this many walks on this process (for an estimate)
};
using EnvelopeProgress = std::function<void(const EnvelopeProgressState&)>;

/// Runs the campaign: the undisturbed walk of every configuration (gait phases), then every
/// cell's threshold search and the scans, spread over the ProcessGroup's ranks and `jobs`
/// threads each. Collective under MPI: every rank returns the whole result.
Expected<EnvelopeResult> runEnvelope(const EnvelopePlant& plant, const EnvelopeOptions& options,
                                     const EnvelopeProgress& progress = {});

/// Per (configuration, direction): the cells' thresholds over the phases (each the median over
/// its realisations), their median and minimum.
struct DirectionSummary {
  double azimuth_deg = 0;
  std::vector<double> thresholds;
  double median = 0;
  double min = 0;
};
std::vector<DirectionSummary> directionSummaries(const EnvelopeResult& result, int configuration);

/// envelope.md's table: per direction the median and min threshold of every configuration and
/// the median ratio reactive / no_reactive (when both are compared), the row over all cells,
/// the cell-by-cell comparison, and a warning for a configuration whose undisturbed walk fell.
void addEnvelopeTable(MarkdownReport& md, const EnvelopeResult& result);

std::string envelopeCsv(const EnvelopeResult& result);
std::string envelopeJson(const EnvelopeResult& result);
std::string envelopeMarkdown(const EnvelopeResult& result, bool plots_rendered);
std::string envelopeScanCsv(const EnvelopeResult& result);

/// envelope.csv, envelope.json, envelope.md, polar.png (median and min threshold per direction,
/// one pair of curves per configuration), heatmap_<configuration>.png (direction x phase) and,
/// with scans, scan.csv, in `dir` (created).
struct EnvelopeOutputs {
  std::vector<std::filesystem::path> files;
  bool plots_rendered = false;
};
Expected<EnvelopeOutputs> writeEnvelopeOutputs(const EnvelopeResult& result,
                                               const std::filesystem::path& dir,
                                               const std::optional<std::filesystem::path>& gnuplot);

}  // namespace rstep::experiments
